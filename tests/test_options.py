"""Task options and bad input: actions, observation subsets, noise, perturbations."""

import numpy as np
import pytest

from dmgait import suite
from dmgait import task as task_module


@pytest.mark.parametrize('call,message', [
    (lambda: suite.load('arm', 'gait_cube_z'), "Unknown domain 'arm'; allowed: hand"),
    (lambda: suite.load('hand', 'gait_cup_z'), 'allowed: .*gait_cube_x, gait_cube_y, gait_cube_z'),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'colour': 1}),
     "Unknown task_kwargs \\['colour'\\]; allowed: init"),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'init': 'palm'}),
     "Unknown init 'palm'; allowed: sgs, fixed"),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'observations': ['q', 'v']}),
     "Unknown or empty observations \\['v'\\]; allowed: any non-empty subset of q, q_d"),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'observations': []}),
     'Unknown or empty observations'),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'noise': {'qq': 1.0}}),
     "Unknown noise \\['qq'\\]; allowed: q, q_d, c, t_n"),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'noise': {'q': -1.0}}),
     'Noise scales must be finite and >= 0'),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'perturbation_force': -1}),
     'perturbation_force must be >= 0'),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'sink_cost': -1}),
     'sink_cost must be >= 0'),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'init': 'fixed', 'bank_size': 3}),
     "for init='fixed'"),
    (lambda: suite.load('hand', 'gait_cube_z', task_kwargs={'bank_size': 0}),
     'bank_size must be at least 1'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'gait_fraction': 0.5}),
     "Unknown task_kwargs \\['gait_fraction'\\]"),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'action_scale': 0.0}),
     r'action_scale must be > 0 \(rad per control step\), got 0.0'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'action_scale': float('nan')}),
     'action_scale must be > 0'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'settle_time': 0}),
     r'settle_time must be > 0 \(s\), got 0'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'sector': -1.0}),
     r'sector must be > 0 \(rad\), got -1.0'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'physics': {'timestep': 0.003}}),
     'physics timestep must divide the control step'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'hand_orientation': 'left'}),
     "Unknown hand_orientation 'left'; allowed: up, sideways, down, random, a rotation matrix"),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'hand_orientation': np.eye(3) * 2}),
     'hand_orientation must be one of up, sideways, down, random'),
    (lambda: suite.load('hand', 'gait_sphere_z', task_kwargs={'hand_orientation': -np.eye(3)}),
     'a rotation matrix or a unit quaternion'),
])
def test_bad_options_say_what_is_allowed(call, message):
  with pytest.raises(ValueError, match=message):
    call()


@pytest.fixture
def env(make_env):
  env = make_env('gait_sphere_z')
  env.reset()
  return env


@pytest.mark.parametrize('action,message', [
    (np.zeros(14), r'Action has shape \(14,\); expected \(15,\)'),
    (np.zeros((3, 5)), r'Action has shape \(3, 5\)'),
    (np.full(15, np.nan), 'Action must be finite'),
    (np.r_[np.zeros(14), np.inf], 'Action must be finite'),
])
def test_bad_actions_are_refused(env, action, message):
  before = env.task.hand.joint_setpoints(env.physics)
  with pytest.raises(ValueError, match=message):
    env.step(action)
  np.testing.assert_array_equal(env.task.hand.joint_setpoints(env.physics), before)


@pytest.mark.parametrize('make_action', [
    lambda a: a.tolist(),
    lambda a: np.repeat(a, 2)[::2],  # A strided view.
    lambda a: a[::-1].copy()[::-1],  # Negative strides.
    lambda a: a.astype(np.float32),
])
def test_any_array_like_action_moves_setpoints_as_its_float64_array(make_env, make_action):
  action = np.linspace(-1.5, 1.5, 15)  # Some beyond the limits of 1.
  setpoints = []
  for act in (np.array(make_action(action), dtype=np.float64), make_action(action)):
    env = make_env('gait_sphere_z')
    env.reset()
    env.step(act)
    setpoints.append(env.task.hand.joint_setpoints(env.physics))
  np.testing.assert_array_equal(setpoints[1], setpoints[0])


def test_action_moves_setpoints_by_the_scale(env):
  hand = env.task.hand
  before = hand.joint_setpoints(env.physics).copy()
  action = np.zeros(15)
  action[1], action[4] = 1.0, -0.5
  env.step(action)
  change = hand.joint_setpoints(env.physics) - before
  expected = np.zeros(15)
  expected[1], expected[4] = task_module.ACTION_SCALE, -0.5 * task_module.ACTION_SCALE
  np.testing.assert_allclose(change, expected, atol=1e-12)
  before = hand.joint_setpoints(env.physics).copy()
  env.step(np.r_[np.zeros(4), -7.0, np.zeros(10)])  # Beyond -1: clipped to -1.
  change = hand.joint_setpoints(env.physics) - before
  assert change[4] == pytest.approx(-task_module.ACTION_SCALE, abs=1e-12)


@pytest.mark.parametrize('direction', [1.0, -1.0])
def test_setpoints_stop_at_the_joint_limits_and_turn_back_at_once(env, direction):
  # A set-point that could wind up past its joint's limit would need as many
  # steps back before the joint moved at all.
  hand = env.task.hand
  low, high = env.physics.bind(hand.joints).range.T
  limit = high if direction > 0 else low
  hand.set_joint_setpoints(env.physics, limit)
  env.step(np.full(15, direction))
  np.testing.assert_allclose(hand.joint_setpoints(env.physics), limit, atol=1e-12)
  env.step(np.full(15, -direction))
  np.testing.assert_allclose(hand.joint_setpoints(env.physics),
                             limit - direction * task_module.ACTION_SCALE, atol=1e-12)


def test_observation_subsets_are_the_papers_components(make_env):
  env = make_env('gait_cube_z', observations=('q', 'n_hat'))
  assert set(env.observation_spec()) == {
      'hand/joint_positions', 'hand/fingertip_contact_normals'}


def test_log_observables_add_reward_inputs_and_object_state(make_env):
  env = make_env('gait_cube_z', log_observables=True)
  timestep = env.reset()
  for name in ('angular_velocity_about_axis', 'axis_angle', 'fingertip_contacts',
               'fingertips_only', 'cube/position', 'cube/orientation',
               'cube/angular_velocity', 'cube/linear_velocity'):
    assert name in timestep.observation
  timestep = env.step(np.zeros(15))
  assert timestep.observation['fingertip_contacts'] == env.task.grasp_state.num_contacts


def test_joint_noise_is_seeded_and_has_its_scale(make_env):
  def observed(seed):
    env = make_env('gait_sphere_z', noise={'q': 0.05}, random=seed)
    timestep = env.reset()
    truth = env.task.hand.joint_positions(env.physics)
    return timestep.observation['hand/joint_positions'] - truth
  first, second, other = observed(1), observed(1), observed(2)
  np.testing.assert_array_equal(first, second)
  assert not np.array_equal(first, other)
  assert 0.02 < np.std(np.r_[first, other]) < 0.1


def test_force_noise_is_relative(make_env):
  env = make_env('gait_cube_z', init='fixed', noise={'t_n': 0.25})
  env.reset()
  # Composer's reset ends with a forward pass without actuation: redo it.
  env.physics.forward()
  noisy = []
  for _ in range(40):
    env.task.hand.after_step(env.physics, env.random_state)
    noisy.append(env.task.hand.touch.forces)
  quiet = make_env('gait_cube_z', init='fixed')
  quiet.reset()
  truth = quiet.task.hand.touch.forces
  ratios = np.array(noisy) / truth
  assert 0.15 < np.std(ratios) < 0.35
  assert np.mean(ratios) == pytest.approx(1.0, abs=0.1)


def test_perturbation_force_has_its_magnitude_and_rate(make_env):
  env = make_env('gait_cube_z', init='fixed', perturbation_force=1.5, perturbation_rate=10.0)
  env.reset()
  body = env.task.object.body_id
  forces = []
  for _ in range(20):  # One second at 20 Hz.
    env.step(np.zeros(15))
    forces.append(env.physics.data.xfrc_applied[body, :3].copy())
  np.testing.assert_allclose(np.linalg.norm(forces, axis=1), 1.5)
  assert len({tuple(f) for f in forces}) == 10
  calm = make_env('gait_cube_z', init='fixed')
  calm.reset()
  calm.step(np.zeros(15))
  np.testing.assert_array_equal(calm.physics.data.xfrc_applied, 0.0)
