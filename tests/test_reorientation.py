"""The re-orientation tasks: their targets, their error and their success, by meaning."""

import math

import numpy as np
import pytest

from dmgait import geometry
from dmgait import grasp
from dmgait import reorientation
from dmgait import suite


def test_uniform_rotations_have_the_angles_of_uniform_rotations():
  random_state = np.random.RandomState(0)
  angles = [reorientation.rotation_angle(geometry.random_rotation(random_state))
            for _ in range(4000)]
  # Uniform over rotations, the angle has density (1 - cos t) / pi on [0, pi]:
  # its mean is pi/2 + 2/pi, and P(t < a) = (a - sin a) / pi.
  assert np.mean(angles) == pytest.approx(math.pi / 2 + 2 / math.pi, abs=0.03)
  assert np.mean(np.array(angles) < 1.0) == pytest.approx((1.0 - math.sin(1.0)) / math.pi,
                                                          abs=0.02)


@pytest.mark.parametrize('targets', reorientation.TARGETS)
def test_targets_are_drawn_from_their_distribution(make_env, targets):
  env = make_env('reorient_cube', targets=targets, random=3)
  for _ in range(5):
    timestep = env.reset()
    start = env.task.object_orientation(env.physics)
    turn = env.task.target @ start.T
    error = reorientation.rotation_angle(turn)
    assert timestep.observation['orientation_error'] == pytest.approx(error)
    np.testing.assert_allclose(timestep.observation['target_orientation'],
                               env.task.target.ravel())
    if targets == 'z':  # A turn about the hand's z axis leaves z where it was.
      np.testing.assert_allclose(turn[:, 2], [0.0, 0.0, 1.0], atol=1e-9)
    if targets == 'far':
      assert error >= math.pi / 2


def test_a_held_object_at_its_target_succeeds_and_ends_the_episode(make_env):
  env = make_env('reorient_sphere', random=0)
  env.reset()
  here = env.task.object_orientation(env.physics)
  tilt = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(0.6), -math.sin(0.6)],
                   [0.0, math.sin(0.6), math.cos(0.6)]])
  env.task.set_target(env.physics, tilt @ here)  # 0.6 rad away: not reached.
  timestep = env.step(np.zeros(15))
  assert not timestep.last() and timestep.reward == 0.0
  assert timestep.observation['orientation_error'] == pytest.approx(0.6, abs=0.05)
  env.task.set_target(env.physics, env.task.object_orientation(env.physics))
  assert env.task.grasp_state.held_by_fingertips
  timestep = env.step(np.zeros(15))
  assert env.task.succeeded
  assert timestep.last() and timestep.reward == 1.0 and timestep.discount == 0.0


def test_the_object_position_is_where_its_centre_is_held(make_env):
  env = make_env('reorient_cube', random=0)
  timestep = env.reset()
  held = timestep.observation['object_position']
  assert np.linalg.norm(held - grasp.GRASP_CENTRE) < grasp.DROP_DISTANCE  # Within the fingers.
  # The camera's position follows the object: moved 1 cm along the hand's y, it reads 1 cm.
  address = env.task.object.qpos_address
  env.physics.data.qpos[address + 1] += 0.01
  env.physics.forward()
  np.testing.assert_allclose(env.task.object_position(env.physics) - held, [0.0, 0.01, 0.0],
                             atol=1e-9)


def test_bad_targets_are_refused(make_env):
  with pytest.raises(ValueError, match="Unknown targets 'near'; allowed: uniform, far, z"):
    suite.load('hand', 'reorient_cube', task_kwargs=dict(targets='near'))
  with pytest.raises(ValueError, match='targets: options of the reorient tasks'):
    suite.load('hand', 'gait_cube_z', task_kwargs=dict(targets='z'))
  env = make_env('reorient_cube')
  env.reset()
  with pytest.raises(ValueError, match='3x3 rotation matrix'):
    env.task.set_target(env.physics, np.ones((3, 3)))


def _tilted(env, angle):
  """The object's orientation turned by `angle` (rad) about the hand's x."""
  c, s = math.cos(angle), math.sin(angle)
  return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]]) @ env.task.object_orientation(env.physics)


@pytest.mark.parametrize('tolerance,reached', [(0.1, False), (0.3, True)])
def test_a_target_is_reached_within_the_tolerance_asked(make_env, tolerance, reached):
  env = make_env('reorient_sphere', random=0, tolerance=tolerance)
  env.reset()
  env.task.set_target(env.physics, _tilted(env, 0.2))
  timestep = env.step(np.zeros(15))
  assert env.task.grasp_state.held_by_fingertips
  assert env.task.succeeded == reached and timestep.last() == reached


def test_a_settled_success_waits_for_the_object_to_stop_turning(make_env):
  env = make_env('reorient_sphere', random=0, settled_speed=0.5)
  env.reset()
  env.step(np.zeros(15))
  env.task.set_target(env.physics, env.task.object_orientation(env.physics))
  state = env.task.grasp_state
  assert state.held_by_fingertips and np.linalg.norm(state.angular_velocity) < 0.5
  assert env.task.succeeded  # At its target and still.
  env.physics.data.qvel[env.physics.model.nv - 3:] = [0.0, 0.0, 2.0]  # Spun about z.
  env.physics.forward()
  env.task.after_step(env.physics, np.random.RandomState(0))
  assert env.task.grasp_state.held_by_fingertips and not env.task.succeeded


def test_consecutive_goals_draw_a_new_target_after_each_success(make_env):
  env = make_env('reorient_sphere', random=0, consecutive=True)
  timestep = env.reset()
  for goal in range(3):
    first = env.task.target.copy()
    env.task.set_target(env.physics, env.task.object_orientation(env.physics))
    timestep = env.step(np.zeros(15))
    assert timestep.reward == 1.0 and not timestep.last()
    assert env.task.successes == goal + 1
    assert not np.allclose(env.task.target, first)  # A new goal, observed.
    np.testing.assert_allclose(timestep.observation['target_orientation'], env.task.target.ravel())
  # A goal not reached in its time ends the episode, as a time limit (discount 1).
  for _ in range(round(reorientation.GOAL_TIME_LIMIT / env.control_timestep())):
    timestep = env.step(np.zeros(15))
    if timestep.last():
      break
  assert timestep.last() and (timestep.discount == 1.0 or env.task.grasp_state.dropped)
  assert env.task.successes == 3 and len(env.task.goal_seconds) == 3
