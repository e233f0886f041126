"""Measures the environment's speed against raw MuJoCo on the same model, in one process.

    python -m dmgait.benchmark --task gait_cube_z --steps 2000

The default physics (`dmgait.task.PHYSICS`) is timed against --reference, the
2 ms steps that every task used before the physics-step study, alternating in
--rounds so that the machine's drift reaches both alike.

Each control step is timed twice on the same state: once as `env.step(action)`,
once as the bare MuJoCo calls it makes (`environment.step_physics`: the
physics steps and the forward pass that reads the sensors at their end) on a
copy of the data taken just before it, with the set-points the step applied.
Their ratio is the cost of everything the environment adds in Python (action
handling, touch, reward, observations). The copy's calls run with MuJoCo's
code and data hot from the step just made, so dmgait's environment is also
timed against its MuJoCo calls where env.step makes them ("in place"), which
the Python between them leaves colder. The same is measured for composer's
stock `Environment` against its `mj_step` calls, one per physics step, and
the time of a reset from the bank. The speed-up of the default over the
reference includes everything, the forward pass too. Last, env.step's Python
in place, piece by piece: the task's action, the grasp state and reward, the
hand's touch readings, the observations, and the rest (composer's step).
"""

import collections
import contextlib
import time

from absl import app
from absl import flags
from dm_control import composer
import mujoco
import numpy as np

from dmgait import environment as environment_module
from dmgait import suite
from dmgait import task as task_module

_BLOCK = 50  # Steps per block of the median ratio.


@contextlib.contextmanager
def timed_calls(owner, name, seconds, key):
  """Adds to `seconds[key]` the time of every call of `owner.name` (patched while open)."""
  method, own = getattr(owner, name), vars(owner).get(name)

  def timed(*args):
    start = time.perf_counter()
    result = method(*args)
    seconds[key] += time.perf_counter() - start
    return result

  setattr(owner, name, timed)
  try:
    yield
  finally:
    if own is None:  # An instance's method: its class's again.
      delattr(owner, name)
    else:
      setattr(owner, name, own)


def python_in_place(env, steps, seed):
  """Microseconds per env.step of dmgait's `Environment` outside MuJoCo, piece by piece."""
  task = env.task
  pieces = {'action (task.before_step)': (task, 'before_step'),
            'grasp state, reward (task.after_step)': (task, 'after_step'),
            'touch (hand.after_step)': (task.hand.touch, 'update'),
            # Composer makes a new updater at every reset: patch its class.
            'observations': (environment_module._Updater, 'get_observation')}
  seconds = collections.defaultdict(float)
  with contextlib.ExitStack() as stack:
    for name, (owner, method) in pieces.items():
      stack.enter_context(timed_calls(owner, method, seconds, name))
    in_place = np.zeros(steps)
    env_seconds, _ = time_steps(env, steps, seed, in_place)
  timed = {name: seconds[name] for name in pieces}
  timed['rest (composer\'s step)'] = env_seconds.sum() - in_place.sum() - sum(timed.values())
  return {name: value / steps * 1e6 for name, value in timed.items()}


def time_steps(env, steps, seed, in_place=None):
  """Returns per-step seconds in env.step and in the same raw MuJoCo calls.

  `in_place`: an array of `steps` to fill with the seconds each env.step spent
  in its own MuJoCo calls (dmgait's `Environment` only).
  """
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
    stages_current = getattr(env, 'physics_stages_current', None)
    action = rng.uniform(spec.minimum, spec.maximum, spec.shape)
    physics_seconds = collections.defaultdict(float)
    with timed_calls(environment_module, 'step_physics', physics_seconds, 'physics'):
      start = time.perf_counter()
      timestep = env.step(action)
      env_seconds[i] = time.perf_counter() - start
    if in_place is not None:
      in_place[i] = physics_seconds['physics']
    scratch.ctrl[:] = data.ctrl
    start = time.perf_counter()
    if stages_current is None:  # composer's stock Environment.
      for _ in range(substeps):
        mujoco.mj_step(model, scratch)
    else:
      environment_module.step_physics(model, scratch, substeps, stages_current)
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
  try:
    reference = task_module.parse_physics(flags.FLAGS.reference)
    env = suite.load('hand', flags.FLAGS.task, task_kwargs=dict(random=flags.FLAGS.seed))
  except ValueError as e:
    raise SystemExit(f'error: {e}') from None
  slow = suite.load('hand', flags.FLAGS.task, task_kwargs=dict(random=flags.FLAGS.seed, physics=reference))
  stock = composer.Environment(
      suite.load('hand', flags.FLAGS.task).task, time_limit=task_module.TIME_LIMIT,
      random_state=flags.FLAGS.seed, strip_singleton_obs_buffer_dim=True)
  rates = {}
  for name, environment in (('dmgait Environment', env), ('composer.Environment', stock),
                            (f'reference {flags.FLAGS.reference}', slow)):
    substeps = round(environment.control_timestep() / environment.physics.timestep())
    print(f'{name}: {substeps} physics steps of {environment.physics.timestep() * 1e3:g} ms '
          f'per control step, {flags.FLAGS.steps} control steps a round')
  for round_ in range(flags.FLAGS.rounds):
    for name, environment in (('dmgait Environment', env), ('composer.Environment', stock),
                              ('reference', slow)):
      in_place = np.zeros(flags.FLAGS.steps) if environment is env else None
      env_s, raw_s = time_steps(environment, flags.FLAGS.steps, flags.FLAGS.seed + round_,
                                in_place)
      total, median = ratios(env_s, raw_s)
      substeps = round(environment.control_timestep() / environment.physics.timestep())
      rates.setdefault(name, []).append(flags.FLAGS.steps / env_s.sum())
      print(f'  {name:21s} {flags.FLAGS.steps / env_s.sum():7.0f} control steps/s   '
            f'env.step / raw MuJoCo = {total:.3f} (median of {_BLOCK}-step blocks '
            f'{median:.3f})   (raw: {flags.FLAGS.steps * substeps / raw_s.sum():.0f} '
            f'physics steps/s)')
      if in_place is not None:
        total, median = ratios(env_s, in_place)
        print(f'  {"":21s} {"":20s}   env.step / its MuJoCo calls in place = {total:.3f} '
              f'(median of {_BLOCK}-step blocks {median:.3f})')
  speedups = [a / b for a, b in zip(rates['dmgait Environment'], rates['reference'])]
  print(f'  default / reference control steps/s: {np.median(speedups):.2f} '
        f'(median of rounds: {", ".join(f"{x:.2f}" for x in speedups)})')
  pieces = python_in_place(env, flags.FLAGS.steps, flags.FLAGS.seed)
  print(f'  env.step\'s Python in place, per step: {sum(pieces.values()):.1f} us = '
        + ', '.join(f'{name} {us:.1f}' for name, us in pieces.items()))
  start = time.perf_counter()
  for _ in range(flags.FLAGS.resets):
    env.reset()
  reset_ms = (time.perf_counter() - start) / flags.FLAGS.resets * 1e3
  print(f'  reset from the bank: {reset_ms:.3f} ms '
        f'({len(env.task.initializer.bank["qpos"])} grasps)')
  for environment in (env, stock, slow):
    environment.close()


if __name__ == '__main__':
  # Defined here, not on import: the physics-step study imports `time_steps`.
  flags.DEFINE_string('task', 'gait_cube_z', 'Task of the hand domain.')
  flags.DEFINE_integer('steps', 2000, 'Control steps to time per environment.')
  flags.DEFINE_integer('resets', 200, 'Resets to time.')
  flags.DEFINE_integer('seed', 0, 'Seed of the episodes and the actions.')
  flags.DEFINE_string('reference', 'timestep=0.002', 'Physics to compare the default with (PhysicsOptions fields, e.g. timestep=0.002).')
  flags.DEFINE_integer('rounds', 3, 'Rounds of the default and the reference, one after the other.', lower_bound=1)
  app.run(main)
