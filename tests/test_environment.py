"""The batched control step: the same physics as 25 `mj_step` calls, sensors read at the last."""

import mujoco
import numpy as np
import pytest

from dmgait import task as task_module

SUBSTEPS = round(task_module.CONTROL_TIMESTEP / task_module.PHYSICS_TIMESTEP)


def _raw_copy(env):
  model = env.physics.model.ptr
  scratch = mujoco.MjData(model)
  mujoco.mj_copyData(scratch, model, env.physics.data.ptr)
  return model, scratch


@pytest.mark.parametrize('task_name', ['gait_sphere_z', 'gait_cube_x'])
def test_a_control_step_is_the_physics_of_25_mj_steps(make_env, task_name):
  env = make_env(task_name)
  env.reset()
  rng = np.random.RandomState(0)
  for _ in range(5):
    model, scratch = _raw_copy(env)
    env.step(rng.uniform(-1.0, 1.0, 15))
    scratch.ctrl[:] = env.physics.data.ctrl
    for _ in range(SUBSTEPS):
      mujoco.mj_step(model, scratch)
    np.testing.assert_allclose(env.physics.data.qpos, scratch.qpos, rtol=0, atol=1e-12)
    np.testing.assert_allclose(env.physics.data.qvel, scratch.qvel, rtol=0, atol=1e-12)


def test_sensors_describe_the_start_of_the_last_physics_step(make_env):
  env = make_env('gait_sphere_z')
  env.reset()
  env.step(np.zeros(15))
  model, scratch = _raw_copy(env)
  action = np.full(15, 0.5)
  timestep = env.step(action)
  scratch.ctrl[:] = env.physics.data.ctrl
  for _ in range(SUBSTEPS - 1):
    mujoco.mj_step(model, scratch)
  mujoco.mj_forward(model, scratch)
  sensor = model.sensor('object_angular_velocity')
  np.testing.assert_allclose(
      env.task.grasp_state.angular_velocity,
      scratch.sensordata[sensor.adr[0]:sensor.adr[0] + 3], rtol=0, atol=1e-9)
  touch = model.sensor('hand/finger0_touch')
  assert timestep.observation['hand/fingertip_contact_forces'][0] == pytest.approx(
      sum(scratch.sensordata[touch.adr[0] + 1:touch.adr[0] + touch.dim[0]:7]), abs=1e-9)
  # Joint positions describe the end of the step.
  np.testing.assert_array_equal(timestep.observation['hand/joint_positions'],
                                env.task.hand.joint_positions(env.physics))


def test_buffered_observables_keep_composers_updater(make_env):
  env = make_env('gait_sphere_z')
  env.task.hand.observables.joint_positions.buffer_size = 3
  env.reset()
  first = env.step(np.zeros(15)).observation['hand/joint_positions']
  second = env.step(np.zeros(15)).observation['hand/joint_positions']
  assert first.shape == second.shape == (3, 15)
  np.testing.assert_array_equal(second[-1], env.task.hand.joint_positions(env.physics))
  np.testing.assert_array_equal(second[0], first[-1])
