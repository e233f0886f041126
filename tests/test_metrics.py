"""Physical metrics by their meaning: an object spun at a known rate turns a known angle."""

from dm_control import mjcf
import mujoco
import numpy as np
import pytest

from dmgait import metrics


@pytest.mark.parametrize('rate', [1.0, -0.5])
def test_a_freely_spinning_object_turns_rate_times_time(make_env, rate):
  env = metrics.PhysicalMetrics(make_env('gait_sphere_z', init='fixed'))
  env.reset()
  physics = env.physics
  # No contacts, no gravity: the sphere spins about the hand's z axis at `rate`.
  physics.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
  physics.model.opt.gravity[:] = 0.0
  joint = physics.bind(mjcf.get_frame_freejoint(env.task.object.mjcf_model))
  body = env.task.object.body_id
  # A free joint's angular velocity is in the body frame.
  omega = physics.data.xmat[body].reshape(3, 3).T @ np.array([0.0, 0.0, rate])
  physics.data.qvel[:] = 0.0
  physics.data.qvel[joint.dofadr + 3:joint.dofadr + 6] = omega
  steps = 150  # 7.5 s.
  for _ in range(steps):
    env.step(np.zeros(15))
  summary = env.summary()
  assert not summary['dropped'] and summary['steps'] == steps
  assert summary['rotation_rad'] == pytest.approx(rate * steps * env.control_timestep(), rel=1e-3)
  assert summary['rotation_marks'] == [pytest.approx(rate * 5.0, rel=1e-3)]
  assert summary['contacts'][0] == steps  # Nothing touches it.
