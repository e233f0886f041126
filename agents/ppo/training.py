"""A PPO run from its settings to its last checkpoint: what `agents/run_ppo.py` runs.

A run directory holds config.json (the run's settings: the task, its options
as `suite.load`'s task_kwargs, the seed, the budget and the PPO config),
metrics.csv, learning_curve.png and checkpoints/. A new run writes its
settings once; a resumed run reads them back and goes on from its last
checkpoint exactly as if it had not stopped.
"""

import concurrent.futures
import dataclasses
import fcntl
import json
import os
import pathlib
import signal
import socket
import time

from agents.ppo import acting
from agents.ppo import builder as builder_module
from agents.ppo import checkpoints
from agents.ppo import cluster
from agents.ppo import config as config_module
from agents.ppo import loading
from agents.ppo import run_logs
from dmgait import atomic

KEEP_CHECKPOINTS = 3
LOCK = '.run.lock'


class RunError(Exception):
  """A run that cannot start or resume, and why."""


def own(directory):
  """Takes `directory` for this process alone, or raises RunError naming its owner.

  The lock is the kernel's (flock), so it goes with the process however that
  ends: a lock file left by a killed run is free. Once owned, the files a
  killed run was writing (`*.tmp`) are removed. Returns the open lock file,
  which must be kept.
  """
  directory = pathlib.Path(directory)
  directory.mkdir(parents=True, exist_ok=True)
  lock = open(directory / LOCK, 'a+')  # pylint: disable=consider-using-with
  try:
    fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
  except BlockingIOError:
    lock.seek(0)
    owner = lock.read().strip() or 'another process'
    lock.close()
    raise RunError(f'{directory} belongs to a run in progress ({owner}); wait for it to end '
                   'or pass another --run_dir') from None
  lock.seek(0)
  lock.truncate()
  lock.write(f'pid {os.getpid()} on {socket.gethostname()}, since '
             f'{time.strftime("%Y-%m-%d %H:%M:%S")}\n')
  lock.flush()
  for stale in [*directory.glob('*.tmp'), *directory.glob('checkpoints/*.tmp')]:
    stale.unlink()
  return lock


@dataclasses.dataclass
class Run:
  """A run's directory, settings and PPO config; its saved state and its source's, if any."""
  directory: pathlib.Path
  settings: dict
  config: config_module.PPOConfig = None
  saved: dict = None
  source: tuple = None  # (settings, config, saved) of the run it starts from.
  lock: object = None  # This process's hold on the directory (`own`).


def new(directory, task, task_kwargs, seed, num_steps, num_workers, init_from=None):
  """A new run's settings, checked; its PPO config is made once its task is built (`prepare`)."""
  directory = pathlib.Path(directory)
  try:
    recorded = loading.training_task_kwargs(task_kwargs)
  except ValueError as e:
    raise RunError(f'--task_kwargs: {e}') from None
  lock = own(directory)
  if checkpoints.list_checkpoints(directory / 'checkpoints'):
    raise RunError(f'{directory} already holds a run; pass --resume or another --run_dir')
  settings = dict(task=task, seed=seed, num_steps=num_steps, num_workers=num_workers,
                  task_kwargs=recorded)
  run = Run(directory, settings, lock=lock)
  if init_from:
    try:
      run.source = loading.load_run(init_from)
    except checkpoints.CheckpointError as e:
      raise RunError(f'--init_from: {e}') from None
    settings['init_from'] = dict(run=str(init_from), task=run.source[0]['task'],
                                 env_steps=run.source[2]['env_steps'])
  return run


def resume(directory, num_steps=None):
  """The run in `directory`, to go on from its last checkpoint up to `num_steps`.

  `num_steps` None keeps the budget the run recorded; a budget it has already
  trained is refused.
  """
  if not pathlib.Path(directory).is_dir():
    raise RunError(f'cannot resume: no run directory {directory}')
  lock = own(directory)
  try:
    # A run stopped before its first checkpoint starts again from its config.
    settings, config, saved = loading.load_run(directory, missing_ok=True)
  except checkpoints.CheckpointError as e:
    raise RunError(f'cannot resume: {e}') from None
  done = saved['env_steps'] if saved else 0
  num_steps = settings['num_steps'] if num_steps is None else num_steps
  if num_steps <= done:
    raise RunError(f'cannot resume: {directory} has trained {done:,} of --num_steps {num_steps:,};'
                   ' give a larger --num_steps to train on')
  settings['num_steps'] = num_steps  # A resumed run may train longer.
  return Run(pathlib.Path(directory), settings, config, saved, lock=lock)


def prepare(run, make_config):
  """Checks the task and the config before any worker starts, and writes config.json.

  `make_config(axis)` makes a new run's PPOConfig for its task's axis. A
  missing grasp bank is built
  here once, with a progress bar, not in every worker. Returns the builder.
  """
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  settings = run.settings
  try:
    probe = suite.load('hand', settings['task'], task_kwargs=dict(
        loading.task_kwargs(settings), log_observables=True))
    if run.config is None:
      run.config = make_config(probe.task.axis)
      settings['ppo'] = dataclasses.asdict(run.config)
      if run.source:
        loading.check_same_networks(run.source, settings)
    builder = builder_module.PPOBuilder(
        run.config, builder_module.environment_sizes(probe, run.config), settings['task'],
        dict(settings['task_kwargs'], log_observables=run.config.privileged_value),
        settings['seed'], settings['num_workers'])
  except ValueError as e:
    raise RunError(e) from None
  probe.reset()
  probe.close()
  run.directory.mkdir(parents=True, exist_ok=True)
  atomic.write_bytes(run.directory / 'config.json', json.dumps(settings, indent=2).encode())
  return builder


class Interrupted:
  """SIGINT (Ctrl-C) asks the run to stop after the iteration under way; a second stops it now."""

  def __init__(self):
    self.asked = False
    self._before = signal.signal(signal.SIGINT, self._ask)

  def _ask(self, signum, frame):
    if self.asked:
      signal.signal(signal.SIGINT, self._before)
      raise KeyboardInterrupt
    self.asked = True

  def restore(self):
    signal.signal(signal.SIGINT, self._before)


def train(run, builder, ray_address=None, checkpoint_every=20):
  """Collects, learns and logs until the run's budget, checkpointing every few iterations.

  Returns the iteration it stopped at if Ctrl-C stopped it (after a
  checkpoint), else None.
  """
  import ray  # pylint: disable=g-import-not-at-top
  from tqdm import tqdm  # pylint: disable=g-import-not-at-top
  settings, config, saved = run.settings, run.config, run.saved
  progress = dict(iteration=0, env_steps=0, wall_time_s=0.0)
  if saved:
    progress = {k: saved[k] for k in progress}
  # The learner is built and compiled in a thread while Ray and the workers start.
  pending = saved and saved.get('pending_variables')
  batches = builder.make_batches(lambda: learner, progress['iteration'],
                                 pending and acting.as_variables(pending))
  building = concurrent.futures.ThreadPoolExecutor(1).submit(
      builder.make_learner, batches, saved and saved['learner'],
      run.source and run.source[2]['learner'])
  try:
    cluster.start(ray_address, settings['num_workers'])
  except cluster.ClusterError as e:
    raise RunError(e) from None
  batches.workers = builder.make_workers()
  learner = building.result()
  logger = run_logs.MetricsCSV(run.directory / 'metrics.csv',
                               resume_iteration=progress['iteration'] if saved else None)

  def checkpoint():
    checkpoints.save(run.directory / 'checkpoints', progress['iteration'],
                     dict(progress, learner=learner.save(),
                          pending_variables=batches.pending_variables),
                     keep=KEEP_CHECKPOINTS)
    run_logs.plot(run.directory / 'metrics.csv', run.directory / 'learning_curve.png',
                  f'{settings["task"]} ({settings["task_kwargs"]["init"]})',
                  run_logs.episode_seconds(config))

  bar = tqdm(total=settings['num_steps'], initial=progress['env_steps'], unit='step',
             disable=None, dynamic_ncols=True)
  batch_size = settings['num_workers'] * config.unroll_length
  interrupted = Interrupted()
  while progress['env_steps'] < settings['num_steps'] and not interrupted.asked:
    start = time.time()
    learner.step()
    seconds = time.time() - start
    progress['iteration'] += 1
    progress['env_steps'] += batch_size
    progress['wall_time_s'] += seconds
    row = run_logs.iteration_row(progress, batches, learner.last_metrics, batch_size, seconds)
    logger.write(row)
    bar.update(batch_size)
    bar.set_postfix(sps=f'{row["steps_per_second"]:.0f}', ret=f'{row["episode_return"]:.1f}',
                    rot=f'{row["rotation_rad"]:.2f}')
    if progress['iteration'] % checkpoint_every == 0:
      checkpoint()
  checkpoint()
  interrupted.restore()
  bar.close()
  ray.shutdown()
  return progress['iteration'] if interrupted.asked else None
