"""Measures the environment's speed against raw MuJoCo on the same model, in one process.

    python -m dmgait.benchmark --task gait_cube_z --steps 2000

Each control step is timed twice on the same state: once as `env.step(action)`,
once as the same number of bare `mujoco.mj_step` calls on a copy of the data
taken just before it, with the set-points the step applied. Their ratio is the
cost of everything the environment adds (action handling, touch, reward,
observations). The same is measured for composer's stock `Environment`, which
steps the physics one timestep at a time, and the time of a reset from the bank.
"""

import time

from absl import app
from absl import flags
from dm_control import composer
import mujoco
import numpy as np

from dmgait import suite
from dmgait import task as task_module

_TASK = flags.DEFINE_string('task', 'gait_cube_z', 'Task of the hand domain.')
_STEPS = flags.DEFINE_integer('steps', 2000, 'Control steps to time per environment.')
_RESETS = flags.DEFINE_integer('resets', 200, 'Resets to time.')
_SEED = flags.DEFINE_integer('seed', 0, 'Seed of the episodes and the actions.')
_BLOCK = 50  # Steps per block of the median ratio.


def time_steps(env, steps, seed):
  """Returns per-step seconds in env.step and in the same raw mj_step calls."""
  rng = np.random.RandomState(seed)
  spec = env.action_spec()
  substeps = round(env.control_timestep() / env.physics.timestep())
  env_seconds, raw_seconds = np.zeros(steps), np.zeros(steps)
  timestep = env.reset()
  model = env.physics.model.ptr
  scratch = mujoco.MjData(model)
  for i in range(steps):
    if timestep.last():
      timestep = env.reset()
    data = env.physics.data.ptr
    mujoco.mj_copyData(scratch, model, data)
    action = rng.uniform(spec.minimum, spec.maximum, spec.shape)
    start = time.perf_counter()
    timestep = env.step(action)
    env_seconds[i] = time.perf_counter() - start
    scratch.ctrl[:] = data.ctrl
    start = time.perf_counter()
    for _ in range(substeps):
      mujoco.mj_step(model, scratch)
    raw_seconds[i] = time.perf_counter() - start
  return env_seconds, raw_seconds


def ratios(env_seconds, raw_seconds, block=_BLOCK):
  """The ratio of the totals, and its median over blocks of `block` steps.

  Other processes on the machine slow some blocks far more than others; the
  median is the overhead of a typical stretch of steps.
  """
  blocks = len(env_seconds) // block
  per_block = (env_seconds[:blocks * block].reshape(blocks, block).sum(1)
               / raw_seconds[:blocks * block].reshape(blocks, block).sum(1))
  return env_seconds.sum() / raw_seconds.sum(), float(np.median(per_block))


def main(argv):
  del argv  # Unused.
  env = suite.load('hand', _TASK.value, task_kwargs=dict(random=_SEED.value))
  stock = composer.Environment(
      suite.load('hand', _TASK.value).task, time_limit=task_module.TIME_LIMIT,
      random_state=_SEED.value, strip_singleton_obs_buffer_dim=True)
  substeps = round(env.control_timestep() / env.physics.timestep())
  print(f'{_TASK.value}: {substeps} physics steps of {env.physics.timestep() * 1e3:g} ms '
        f'per control step, {_STEPS.value} control steps each')
  for name, environment in (('dmgait Environment', env),
                            ('composer.Environment', stock)):
    env_s, raw_s = time_steps(environment, _STEPS.value, _SEED.value)
    total, median = ratios(env_s, raw_s)
    print(f'  {name:21s} {_STEPS.value / env_s.sum():7.0f} control steps/s   '
          f'env.step / raw mj_step = {total:.3f} (median of {_BLOCK}-step blocks '
          f'{median:.3f})   (raw: {_STEPS.value * substeps / raw_s.sum():.0f} mj_step/s)')
  start = time.perf_counter()
  for _ in range(_RESETS.value):
    env.reset()
  reset_ms = (time.perf_counter() - start) / _RESETS.value * 1e3
  print(f'  reset from the bank: {reset_ms:.3f} ms '
        f'({len(env.task.initializer.bank["qpos"])} grasps)')
  env.close()
  stock.close()


if __name__ == '__main__':
  app.run(main)
