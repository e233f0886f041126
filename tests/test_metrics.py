"""Physical metrics by their meaning: an object spun at a known rate turns a known angle."""

from dm_control import mjcf
import mujoco
import numpy as np
import pytest

from dmgait import metrics


def _spinning(make_env, rate, damping_time=None, task='gait_sphere_z', about=(0.0, 0.0, 1.0)):
  """The object alone (no contacts, no gravity) spun about `about` (hand frame) at `rate`.

  With `damping_time` tau the free joint's rotation is damped, so the spin
  decays as exp(-t / tau).
  """
  env = metrics.PhysicalMetrics(make_env(task, init='fixed'))
  env.reset()
  physics = env.physics
  physics.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
  physics.model.opt.gravity[:] = 0.0
  joint = physics.bind(mjcf.get_frame_freejoint(env.task.object.mjcf_model))
  body = env.task.object.body_id
  rotation = slice(int(joint.dofadr) + 3, int(joint.dofadr) + 6)
  if damping_time:
    physics.model.dof_damping[rotation] = physics.model.body_inertia[body] / damping_time
  physics.data.qvel[:] = 0.0
  # A free joint's angular velocity is in the body frame.
  physics.data.qvel[rotation] = physics.data.xmat[body].reshape(3, 3).T @ (
      rate * np.asarray(about))
  return env


@pytest.mark.parametrize('rate', [1.0, -0.5])
def test_a_freely_spinning_object_turns_rate_times_time(make_env, rate):
  env = _spinning(make_env, rate)
  steps = 150  # 7.5 s.
  for _ in range(steps):
    env.step(np.zeros(15))
  summary = env.summary()
  assert not summary['dropped'] and summary['steps'] == steps
  assert summary['rotation_rad'] == pytest.approx(rate * steps * env.control_timestep(), rel=1e-3)
  assert summary['rotation_marks'] == [pytest.approx(rate * 5.0, rel=1e-3)]
  assert summary['contacts'][0] == steps  # Nothing touches it.
  assert summary['rotation_fingertips_rad'] == 0.0  # So no fingertip turned it.


@pytest.mark.parametrize('task,about,counted', [
    ('gait_cylinder_x', (1.0, 0.0, 0.0), 1.0),  # Pivoting is measured about x ...
    ('gait_cylinder_x', (0.0, 0.0, 1.0), 0.0),  # ... not about z,
    ('gait_cube_z', (1.0, 0.0, 0.0), 0.0),  # and a z task counts no turn about x.
    ('gait_cube_z', (0.6, 0.0, 0.8), 0.8)])  # A tilted spin counts its part along k.
def test_the_turn_is_measured_about_the_tasks_own_axis(make_env, task, about, counted):
  rate, steps = 0.8, 60  # 3 s.
  env = _spinning(make_env, rate, task=task, about=about)
  for _ in range(steps):
    env.step(np.zeros(15))
  assert env.summary()['rotation_rad'] == pytest.approx(
      counted * rate * steps * env.control_timestep(), rel=2e-3, abs=2e-3)


def test_the_turn_is_counted_from_orientations_when_the_spin_changes_within_a_step(make_env):
  # The spin decays by 28 % within each 50 ms control step, so w sampled once
  # a step misses part of every step's turn.
  tau, rate = 0.15, 2.0
  env = _spinning(make_env, rate, damping_time=tau)
  steps = 20  # 1 s.
  sampled = 0.0
  for _ in range(steps):
    env.step(np.zeros(15))
    sampled += float(env.task.grasp_state.angular_velocity[2]) * env.control_timestep()
  expected = rate * tau * (1.0 - np.exp(-steps * env.control_timestep() / tau))
  assert env.summary()['rotation_rad'] == pytest.approx(expected, rel=5e-3)
  assert sampled < 0.95 * expected  # What a once-a-step sample of w would count.


def _moves(env, moves):
  """Steps the actions of `moves`, (finger 0's roll, proximal flex, steps) each."""
  env.reset()
  for roll, flex, steps in moves:
    action = np.zeros(15)
    action[:2] = roll, flex
    for _ in range(steps):
      env.step(action)
  return env.summary()


def test_a_fingertip_put_back_elsewhere_on_the_object_is_a_regrasp(make_env):
  env = metrics.PhysicalMetrics(make_env('gait_sphere_z', init='fixed'))
  # Finger 0 flexes out (off the sphere), rolls 11 degrees round it, flexes back
  # in; the other four hold the sphere still.
  moved = _moves(env, [(0, 0, 10), (0, -1, 6), (1, 0, 4), (0, 1, 14), (0, 0, 10)])
  assert not moved['dropped']
  assert moved['regrasps_per_fingertip'] == [1, 0, 0, 0, 0]
  # Out and back in without the roll: it touches the same spot again.
  replaced = _moves(env, [(0, 0, 10), (0, -1, 6), (0, 0, 4), (0, 1, 6), (0, 0, 10)])
  assert replaced['contacts'][5] > 0 and not replaced['dropped']
  assert replaced['regrasps'] == 0
  # Holding still: no fingertip leaves.
  assert _moves(env, [(0, 0, 40)])['regrasps'] == 0
