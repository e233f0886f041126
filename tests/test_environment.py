"""The batched control step: the same physics as its `mj_step` calls, sensors read at its end."""

import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from dmgait import benchmark
from dmgait import environment
from dmgait import task as task_module

SUBSTEPS = round(task_module.CONTROL_TIMESTEP / task_module.PHYSICS.timestep)


def _raw_copy(env):
  model = env.physics.model.ptr
  scratch = mujoco.MjData(model)
  mujoco.mj_copyData(scratch, model, env.physics.data.ptr)
  return model, scratch


@pytest.mark.parametrize('task_name', ['gait_sphere_z', 'gait_cube_x'])
def test_a_control_step_is_the_physics_of_its_mj_steps(make_env, task_name):
  env = make_env(task_name)
  env.reset()
  rng = np.random.RandomState(0)
  for _ in range(5):
    model, scratch = _raw_copy(env)
    env.step(rng.uniform(-1.0, 1.0, 15))
    scratch.ctrl[:] = env.physics.data.ctrl
    for _ in range(SUBSTEPS):
      mujoco.mj_step(model, scratch)
    np.testing.assert_array_equal(env.physics.data.qpos, scratch.qpos)
    np.testing.assert_array_equal(env.physics.data.qvel, scratch.qvel)


def test_sensors_describe_the_end_of_the_control_step(make_env):
  env = make_env('gait_sphere_z')
  env.reset()
  env.step(np.zeros(15))
  model, scratch = _raw_copy(env)
  action = np.full(15, 0.5)
  timestep = env.step(action)
  scratch.ctrl[:] = env.physics.data.ctrl
  for _ in range(SUBSTEPS):
    mujoco.mj_step(model, scratch)
  mujoco.mj_forward(model, scratch)
  np.testing.assert_array_equal(env.physics.data.sensordata, scratch.sensordata)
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


def test_the_benchmark_command_runs_and_its_median_ignores_a_burst():
  env_seconds, raw_seconds = np.full(200, 2e-3), np.full(200, 1e-3)
  env_seconds[:50] *= 10.0  # One block slowed by another process.
  total, median = benchmark.ratios(env_seconds, raw_seconds, block=50)
  assert total == pytest.approx(1.3 / 0.2) and median == pytest.approx(2.0)
  result = subprocess.run(
      [sys.executable, '-m', 'dmgait.benchmark', '--task', 'gait_sphere_z', '--steps', '100',
       '--resets', '5', '--rounds', '2'], capture_output=True, text=True,
      env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert result.returncode == 0, result.stderr[-2000:]
  assert result.stdout.count('env.step / raw MuJoCo') == 3 * 2  # Three environments a round.
  assert result.stdout.count('env.step / its MuJoCo calls in place') == 2  # dmgait's, each round.
  assert "env.step's Python in place, per step" in result.stdout
  assert 'reference timestep=0.002: 25 physics steps of 2 ms' in result.stdout
  assert 'default / reference control steps/s' in result.stdout


def test_the_benchmark_times_the_physics_where_env_step_calls_it(make_env):
  env = make_env('gait_sphere_z')
  step_physics = environment.step_physics
  in_place = np.zeros(20)
  env_seconds, raw_seconds = benchmark.time_steps(env, 20, 0, in_place)
  assert np.all(in_place > 0) and np.all(in_place < env_seconds)
  assert np.all(raw_seconds > 0)
  assert environment.step_physics is step_physics  # Put back as it was.


def test_the_benchmark_times_each_python_piece_of_a_step_and_puts_them_back(make_env):
  env = make_env('gait_sphere_z')
  task, updater_get = env.task, environment._Updater.get_observation
  pieces = benchmark.python_in_place(env, 30, 0)
  assert set(pieces) == {'action (task.before_step)', 'grasp state, reward (task.after_step)',
                         'touch (hand.after_step)', 'observations', "rest (composer's step)"}
  assert all(us > 0 for us in pieces.values()), pieces
  # Patched while timed, then the task's own methods again.
  assert 'before_step' not in vars(task) and 'after_step' not in vars(task)
  assert 'update' not in vars(task.hand.touch)
  assert environment._Updater.get_observation is updater_get
