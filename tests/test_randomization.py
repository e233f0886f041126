"""Randomised physics: each parameter does what it says, drawn from the task's seed."""

import mujoco
import numpy as np
import pytest

from dmgait import randomization
from dmgait import suite


def _fixed(**scales):
  """A randomisation that always draws `scales` (each parameter a range of one value)."""
  return {name: [value, value] for name, value in scales.items()}


def test_a_servo_with_twice_the_gain_pushes_twice_as_hard(make_env):
  forces = []
  for ranges in (None, _fixed(servo_gain=2.0)):
    env = make_env('gait_cube_z', randomization=ranges)
    env.reset()
    physics = env.physics
    physics.data.qvel[:] = 0.0
    setpoints = env.task.hand.joint_setpoints(physics)
    actuators = physics.bind(env.task.hand.actuators)
    joints = physics.bind(env.task.hand.joints)
    env.task.hand.set_joint_setpoints(physics, joints.qpos + 0.01)  # 0.01 rad of error.
    mujoco.mj_forward(physics.model.ptr, physics.data.ptr)
    forces.append(actuators.force.copy())
    env.task.hand.set_joint_setpoints(physics, setpoints)
  nominal, doubled = forces
  # Below the torque limit: kp times the error, from 0.04 N m to 0.08 N m.
  np.testing.assert_allclose(nominal, 0.04, rtol=1e-6)
  np.testing.assert_allclose(doubled, 2 * nominal, rtol=1e-9)


def test_the_contacts_of_fingertips_and_object_take_the_drawn_friction(make_env):
  env = make_env('gait_cube_z', randomization=_fixed(object_friction=0.5, torsional_friction=2.0))
  env.reset()
  physics = env.physics
  tips = set(physics.bind(env.task.hand.fingertips).element_id)
  cube = physics.bind(env.task.object.geom).element_id
  held = [c for c in physics.data.contact[:physics.data.ncon]
          if {c.geom1, c.geom2} & tips and cube in (c.geom1, c.geom2)]
  assert len(held) >= 2
  for contact in held:
    assert contact.friction[0] == pytest.approx(0.5)
    assert contact.friction[2] == pytest.approx(2 * 0.005)  # Torsional: twice the nominal.


def test_an_action_with_latency_moves_the_setpoints_one_step_later(make_env):
  for latency, moved_at in ((0, 1), (1, 2)):
    env = make_env('gait_sphere_z', randomization=_fixed(latency=latency))
    env.reset()
    start = env.task.hand.joint_setpoints(env.physics)
    action = np.full(15, 0.5)
    env.step(action)
    after_one = env.task.hand.joint_setpoints(env.physics)
    env.step(np.zeros(15))
    after_two = env.task.hand.joint_setpoints(env.physics)
    moved = after_one if moved_at == 1 else after_two
    limits = env.physics.bind(env.task.hand.actuators).ctrlrange
    expected = np.clip(start + 0.5 * env.task.action_scale, limits[:, 0], limits[:, 1])
    np.testing.assert_allclose(moved, expected, atol=1e-12)
    assert np.sum(moved > start) >= 10
    if moved_at == 2:
      np.testing.assert_array_equal(after_one, start)  # The first step applied no action.
    else:
      np.testing.assert_array_equal(after_two, after_one)  # The zero action, at once.


def test_mass_and_centre_of_mass_are_drawn_about_the_nominal_each_episode(make_env):
  nominal = make_env('gait_cube_z')
  nominal.reset()
  body = nominal.task.object.body_id
  mass, inertia = nominal.physics.model.body_mass[body], nominal.physics.model.body_inertia[body]
  size = nominal.physics.bind(nominal.task.object.geom).size.copy()
  env = make_env('gait_cube_z', randomization='train', random=3)
  low, high = randomization.TRAIN['object_mass']
  offset = randomization.TRAIN['com_offset'][1]
  ratios = []
  for _ in range(12):
    env.reset()
    model = env.physics.model
    ratio = model.body_mass[body] / mass
    assert low <= ratio <= high  # Drawn from the nominal each time: no compounding.
    (scale,) = set((env.physics.bind(env.task.object.geom).size / size).round(12))
    assert 0.95 <= scale <= 1.05
    np.testing.assert_allclose(model.body_inertia[body], ratio * scale ** 2 * inertia, rtol=1e-9)
    assert np.all(np.abs(model.body_ipos[body]) <= offset)
    ratios.append(ratio)
  assert len(set(ratios)) == 12 and np.ptp(ratios) > 0.3 * (high - low)


def test_the_same_seed_draws_the_same_episode(make_env):
  episodes = []
  for _ in range(2):
    env = make_env('gait_cube_z', randomization='held_out', random=7)
    env.reset()
    observations = [env.step(np.full(15, 0.3)).observation['hand/joint_positions']
                    for _ in range(20)]
    episodes.append((env.physics.model.actuator_gainprm[:, 0].copy(), np.array(observations)))
  np.testing.assert_array_equal(episodes[0][0], episodes[1][0])
  np.testing.assert_array_equal(episodes[0][1], episodes[1][1])


def test_randomised_grasps_settle_from_the_nominal_bank_and_hold(make_env):
  env = make_env('gait_sphere_z', randomization='held_out')
  held = []
  for _ in range(10):
    env.reset()
    held.append(env.task.grasp_state.num_contacts >= 2 and not env.task.grasp_state.dropped)
  assert sum(held) >= 8, held
  assert len(env.task.initializer.bank['qpos']) == 12  # conftest's bank, of the nominal model.


def test_held_out_is_wider_than_train_at_both_ends():
  held_out = randomization.NAMED['held_out']
  for name, (low, high) in randomization.TRAIN.items():
    if name == 'latency':
      assert held_out[name] == (low, high)
      continue
    assert held_out[name][1] > high
    assert held_out[name][0] < low or held_out[name][0] == low == randomization.PARAMETERS[name][1]


@pytest.mark.parametrize('value, message', [
    ('wild', "Unknown randomization 'wild'; allowed: none, train, held_out"),
    ({'gravity': [0, 1]}, "Unknown randomization parameters ['gravity']; allowed: object_mass"),
    ({'object_mass': [1.2, 0.8]}, 'object_mass must be [low, high] with low <= high'),
    ({'joint_friction': [-0.1, 0.1]}, 'and low >= 0'),
    ({'latency': [0, 2]}, 'latency must be [low, high] of 0 or 1 control steps'),
    ({'servo_gain': 'big'}, 'servo_gain must be [low, high]'),
    (3, 'randomization must be one of none, train, held_out or a dict'),
])
def test_bad_randomizations_say_what_is_allowed(value, message):
  with pytest.raises(ValueError, match=message.replace('[', r'\[').replace(']', r'\]')
                     .replace('(', r'\(').replace(')', r'\)')):
    suite.load('hand', 'gait_cube_z', task_kwargs=dict(randomization=value))


@pytest.mark.parametrize('task_name', ['gait_cube_z', 'gait_icosahedron_z'])
def test_a_bigger_object_is_hit_sooner_and_turns_harder(make_env, task_name):
  """A ray from outside meets a 10 % bigger shape 10 % farther from its centre."""
  reach, inertia = [], []
  for ranges in (None, _fixed(object_size=1.1)):
    env = make_env(task_name, randomization=ranges)
    env.reset()
    physics = env.physics
    body = env.task.object.body_id
    geom = physics.bind(env.task.object.geom)
    centre = geom.xpos.copy()
    hits = []
    for direction in geom.xmat.reshape(3, 3).T:  # Along the shape's own axes.
      hit = np.zeros(1, np.int32)
      far = mujoco.mj_ray(physics.model.ptr, physics.data.ptr, centre + 0.2 * direction,
                          -direction, np.array([0, 0, 1, 0, 0, 0], np.uint8), 1, -1, hit)
      assert hit[0] == geom.element_id
      hits.append(0.2 - far)
    reach.append(np.array(hits))
    inertia.append(physics.model.body_inertia[body].copy())
  np.testing.assert_allclose(reach[1], 1.1 * reach[0], rtol=1e-3)
  np.testing.assert_allclose(inertia[1], 1.1 ** 2 * inertia[0], rtol=1e-9)
