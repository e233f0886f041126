"""The reward (paper eq. 2) by its meaning: spin the held object and read the reward."""

import mujoco
import numpy as np
import pytest

from dmgait import grasp
from dmgait import metrics
from dmgait import scripted_gait
from dmgait import task as task_module


def _rotation(quat):
  mat = np.zeros(9)
  mujoco.mju_quat2Mat(mat, quat)
  return mat.reshape(3, 3)


def _spin(env, omega_world, quat=None):
  """Gives the object angular velocity `omega_world` and returns the reward."""
  physics = env.physics
  obj = env.task.object
  start = obj.qpos_address
  if quat is not None:
    physics.data.qpos[start + 3:start + 7] = quat
  physics.forward()
  rotation = _rotation(physics.data.qpos[start + 3:start + 7])
  # A free joint's angular velocity lives in the body's own frame.
  qvel_start = physics.model.jnt_dofadr[physics.model.body_jntadr[obj.body_id]]
  physics.data.qvel[qvel_start:qvel_start + 3] = 0.0
  physics.data.qvel[qvel_start + 3:qvel_start + 6] = rotation.T @ omega_world
  physics.forward()
  env.task.after_step(physics, np.random.RandomState(0))
  return env.task.get_reward(physics)


@pytest.fixture
def held(make_env):
  """The sphere held by all five fingertips, about z."""
  env = make_env('gait_sphere_z', init='fixed')
  env.reset()
  state = env.task.grasp_state
  assert state.num_contacts == 5 and not state.other_hand_contact
  return env


def _random_quat(seed):
  q = np.random.RandomState(seed).normal(size=4)
  return q / np.linalg.norm(q)


@pytest.mark.parametrize('quat_seed', [None, 1, 2])
def test_spin_about_axis_is_rewarded(held, quat_seed):
  quat = None if quat_seed is None else _random_quat(quat_seed)
  assert _spin(held, np.array([0.0, 0.0, 0.3]), quat) == pytest.approx(0.3)


def test_fast_spin_is_clipped_at_r_max(held):
  assert _spin(held, np.array([0.0, 0.0, 2.0])) == pytest.approx(task_module.R_MAX)


def test_spin_against_axis_is_penalised_unclipped(held):
  assert _spin(held, np.array([0.0, 0.0, -2.0])) == pytest.approx(-2.0)


def test_perpendicular_spin_earns_nothing(held):
  assert _spin(held, np.array([0.4, 0.0, 0.0])) == pytest.approx(0.0)


@pytest.mark.parametrize('phi,rewarded', [(0.45, True), (0.55, False)])
def test_axis_angle_limit(held, phi, rewarded):
  speed = 0.3
  omega = speed * np.array([np.sin(phi), 0.0, np.cos(phi)])
  expected = speed * np.cos(phi) if rewarded else 0.0
  assert _spin(held, omega) == pytest.approx(expected)


def test_other_axes(make_env):
  env = make_env('gait_sphere_x', init='fixed')
  env.reset()
  assert _spin(env, np.array([0.2, 0.0, 0.0])) == pytest.approx(0.2)
  assert _spin(env, np.array([0.0, 0.0, 0.2])) == pytest.approx(0.0)


def _open_finger(env, finger):
  """Swings one finger back and out, away from the object."""
  hand = env.task.hand
  index = np.array(env.physics.bind(hand.joints).qposadr).reshape(5, 3)[finger]
  env.physics.data.qpos[index] = (0.0, -0.5, 0.0)


def test_fewer_than_three_fingertips(held):
  for finger in (0, 1, 3):
    _open_finger(held, finger)
  assert _spin(held, np.array([0.0, 0.0, 0.3])) == 0.0
  assert held.task.grasp_state.num_contacts == 2
  assert _spin(held, np.array([0.0, 0.0, -0.3])) == pytest.approx(-0.3)


def test_link_contact_removes_the_positive_branch(held):
  hand = held.task.hand
  index = np.array(held.physics.bind(hand.joints).qposadr).reshape(5, 3)[0]
  # Curl finger 0 so that its distal link, not only its tip, presses the object.
  held.physics.data.qpos[index] = (0.0, 0.45, 0.3)
  reward = _spin(held, np.array([0.0, 0.0, 0.3]))
  state = held.task.grasp_state
  assert state.other_hand_contact and state.num_contacts >= 3
  assert reward == 0.0
  assert _spin(held, np.array([0.0, 0.0, -0.3])) == pytest.approx(-0.3)


def test_object_on_the_palm_is_dropped(held):
  physics = held.physics
  for finger in range(5):
    _open_finger(held, finger)
  start = held.task.object.qpos_address
  physics.data.qpos[start:start + 3] = (0.0, 0.0, 0.035 - 0.001)  # Radius 3.5 cm.
  assert _spin(held, np.array([0.0, 0.0, 0.3])) == 0.0
  state = held.task.grasp_state
  assert state.dropped and state.other_hand_contact
  assert held.task.get_discount(physics) == 0.0
  assert held.task.should_terminate_episode(physics)


def test_a_drop_ends_the_episode(make_env):
  env = make_env('gait_sphere_z', init='fixed')
  env.reset()
  env.task.hand.set_joint_setpoints(env.physics, np.tile((0.0, -0.5, 0.0), 5))
  steps = 0
  timestep = env.step(np.zeros(15))
  while not timestep.last():
    timestep = env.step(np.zeros(15))
    steps += 1
  assert steps < 40, 'a released object should fall within 2 s'
  assert timestep.discount == 0.0


def test_any_unit_axis(grasp_cache):
  del grasp_cache  # Banks go to the test cache.
  from dmgait.suite import hand  # pylint: disable=g-import-not-at-top
  env = hand.gait('sphere', (1.0, 1.0, 0.0), init='fixed', random=0)
  env.reset()
  np.testing.assert_allclose(env.task.axis, np.array([1.0, 1.0, 0.0]) / np.sqrt(2))
  assert _spin(env, np.array([0.2, 0.2, 0.0])) == pytest.approx(0.2 * np.sqrt(2))
  with pytest.raises(ValueError, match='non-zero 3-vector'):
    hand.gait('sphere', (0.0, 0.0, 0.0))
  env.close()


def test_the_rewarded_spin_follows_each_step_of_a_gait(make_env):
  # The reward reads w once a control step, at its end; while the scripted gait
  # strokes and regrasps, that sample rises and falls with the step's own turn
  # (from the object's orientations) and under-counts it a little, as the
  # fingers move the object mostly early in a step.
  env = metrics.PhysicalMetrics(make_env('gait_sphere_z', init='fixed', log_observables=True))
  gait = scripted_gait.ScriptedGait(env)
  timestep = env.reset()
  spins, turns = [], []
  for _ in range(300):  # 15 s: strokes and regrasps.
    before = env.rotation
    timestep = env.step(gait(timestep))
    spins.append(float(timestep.observation['angular_velocity_about_axis']))
    turns.append((env.rotation - before) / env.control_timestep())
  assert not env.summary()['dropped'] and sum(turns) > 0
  assert np.corrcoef(spins, turns)[0, 1] > 0.95
  assert 0.6 < sum(spins) / sum(turns) < 1.0


@pytest.mark.parametrize('height,cost', [(-0.01, 0.1), (-0.004, 0.04), (0.01, 0.0)])
def test_a_sunk_object_costs_its_depth_below_the_grasp_centre(make_env, height, cost):
  env = make_env('gait_sphere_z', init='fixed', sink_cost=10.0)
  env.reset()
  start = env.task.object.qpos_address
  env.physics.data.qpos[start:start + 3] = np.add(grasp.GRASP_CENTRE, (0.0, 0.0, height))
  assert _spin(env, np.zeros(3)) == pytest.approx(-cost)
  assert env.task.grasp_state.depth == pytest.approx(max(0.0, -height))
  assert not env.task.grasp_state.dropped


def test_the_paper_reward_has_no_sink_cost(held):
  start = held.task.object.qpos_address
  held.physics.data.qpos[start + 2] = grasp.GRASP_CENTRE[2] - 0.01
  assert _spin(held, np.zeros(3)) == 0.0
