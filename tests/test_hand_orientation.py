"""Any hand orientation: gravity turns in the hand frame, and nothing but the fingers holds."""

import math

from dm_control import mjcf
import numpy as np
import pytest

from dmgait import hand_orientation
from dmgait import suite
from dmgait.policies import inputs

# Gravity's direction in the hand frame, turned as the module's docstring says.
DIRECTIONS = dict(up=(0, 0, -1), sideways=(0, -1, 0), down=(0, 0, 1))
WITH_GRAVITY = ('q', 'q_d', 'c', 't_n', 'n_hat', 'g')


def _free_fall(env):
  """The object's acceleration in the hand frame over a control step, half a metre from the palm."""
  physics, obj = env.physics, env.task.object
  palm = physics.bind(env.task.hand.palm_frame)
  turn = palm.xmat.reshape(3, 3)
  physics.data.qpos[obj.qpos_address:obj.qpos_address + 3] = palm.xpos + turn @ [0, 0, 0.5]
  physics.data.qvel[:] = 0.0
  physics.forward()
  env.step(np.zeros(15))
  start = int(physics.bind(mjcf.get_frame_freejoint(obj.mjcf_model)).dofadr)
  velocity = physics.data.qvel[start:start + 3]  # The free joint's linear velocity, world frame.
  return turn.T @ velocity / env.control_timestep()


@pytest.mark.parametrize('name', sorted(DIRECTIONS))
def test_the_object_falls_along_the_turned_gravity_and_the_hand_senses_it(name):
  env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(
      init='fixed', hand_orientation=name, observations=WITH_GRAVITY, random=0))
  timestep = env.reset()
  np.testing.assert_allclose(timestep.observation['hand/gravity'], DIRECTIONS[name], atol=1e-9)
  np.testing.assert_allclose(_free_fall(env), 9.81 * np.array(DIRECTIONS[name]), atol=0.05)


def test_a_turned_hand_holds_over_no_table():
  up = suite.load('hand', 'gait_cube_z', task_kwargs=dict(init='fixed'))
  down = suite.load('hand', 'gait_cube_z', task_kwargs=dict(init='fixed', hand_orientation='down'))
  assert up.task.root_entity.table is not None
  assert down.task.root_entity.table is None


def test_an_explicit_turn_is_a_matrix_or_a_quaternion_and_random_is_seeded():
  quarter = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]  # About x, as sideways.
  for given in (quarter, [[1, 0, 0], [0, 0, -1], [0, 1, 0]]):
    env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(
        init='fixed', hand_orientation=given, observations=WITH_GRAVITY))
    np.testing.assert_allclose(env.reset().observation['hand/gravity'], DIRECTIONS['sideways'],
                               atol=1e-9)

  def directions(seed):
    env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(
        init='fixed', hand_orientation='random', observations=WITH_GRAVITY, random=seed))
    return [env.reset().observation['hand/gravity'].copy() for _ in range(20)]
  drawn = directions(3)
  np.testing.assert_array_equal(drawn, directions(3))
  assert len({tuple(d.round(6)) for d in drawn}) == 20
  assert np.allclose(np.linalg.norm(drawn, axis=1), 1.0)
  # Uniform over rotations: gravity's direction is uniform on the sphere, its mean near 0.
  assert np.linalg.norm(np.mean(drawn, axis=0)) < 0.6


def test_the_orientation_is_recorded_as_a_run_records_its_options():
  options = suite.hand.TaskOptions.of(dict(hand_orientation=np.eye(3)))
  recorded = suite.hand.recorded(options)
  assert recorded['hand_orientation'] == np.eye(3).tolist()
  assert suite.hand.TaskOptions.of(recorded) == options
  assert suite.hand.recorded(suite.hand.TaskOptions())['hand_orientation'] == 'up'


@pytest.mark.parametrize('finger_shared', [False, True])
def test_gravity_is_an_input_of_every_finger(finger_shared):
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=dict(
      init='fixed', hand_orientation='sideways', observations=WITH_GRAVITY))
  observation = env.reset().observation
  keys = sorted(observation)
  flat = inputs.flatten(observation, keys, finger_shared)
  np.testing.assert_allclose(flat, inputs.Flattener(keys, finger_shared)(observation), atol=1e-12)
  if finger_shared:  # Each finger's row ends with gravity in its own frame.
    rows = inputs.finger_rows(observation, keys)
    column = sum(np.size(observation[k]) // inputs.NUM_FINGERS
                 for k in keys[:keys.index('hand/gravity')])
    for finger, azimuth in enumerate(inputs.AZIMUTHS):
      c, s = math.cos(azimuth), math.sin(azimuth)
      np.testing.assert_allclose(rows[finger, column:column + 3],
                                 np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
                                 @ DIRECTIONS['sideways'], atol=1e-9)


def test_a_random_turn_starts_from_a_grasp_settled_under_its_gravity():
  env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(
      hand_orientation='random', observations=WITH_GRAVITY, random=5, bank_size=20))
  starts, held = [], 0
  for _ in range(10):
    timestep = env.reset()
    assert env.physics.time() == 0.0  # The settle is not the episode's.
    state = env.task.grasp_state
    held += state.num_contacts >= env.task.initializer.min_contacts and not state.dropped
    starts.append(timestep.observation['hand/joint_positions'].copy())
  assert held >= 8  # Grasps the drawn gravity pulls out are drawn again.
  bank = env.task.initializer.bank
  # Settled again: no start is a banked grasp as it was banked (palm up).
  joints = env.physics.bind(env.task.hand.joints).qposadr
  assert not any(np.allclose(start, row[joints]) for start in starts for row in bank['qpos'])
  again = suite.load('hand', 'gait_cube_z', task_kwargs=dict(
      hand_orientation='random', observations=WITH_GRAVITY, random=5, bank_size=20))
  np.testing.assert_array_equal(again.reset().observation['hand/joint_positions'], starts[0])


def test_a_fixed_turn_has_its_own_bank_settled_under_its_gravity():
  banks = {}
  for name in ('up', 'down'):
    env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(hand_orientation=name,
                                                              bank_size=20, random=0))
    env.reset()
    banks[name] = env.task.initializer.bank
  assert not np.array_equal(banks['up']['qpos'], banks['down']['qpos'])
