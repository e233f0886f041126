"""A run's metrics.csv (an Acme logger) and its learning-curve plot."""

import csv
import io
import math
import os
import pathlib

from acme.utils import loggers
import numpy as np

from dmgait import atomic
from dmgait import task as task_module

COLUMNS = (
    'iteration', 'env_steps', 'wall_time_s', 'steps_per_second', 'episodes',
    'episode_return', 'rotation_rad', 'rotation_fingertips_rad', 'drop_rate',
    'episode_length', 'regrasps', 'loss', 'policy_loss', 'value_loss', 'entropy', 'approx_kl',
    'clip_fraction', 'collect_s', 'learn_s', 'divergences', 'worker_restarts', 'worker_nodes',
    'learner_mb', 'worker_mb')


def resident_mb():
  """This process's resident memory (MB), from /proc (Linux)."""
  with open('/proc/self/statm') as f:
    return int(f.read().split()[1]) * os.sysconf('SC_PAGE_SIZE') / 2**20


def iteration_row(progress, batches, learner_metrics, batch_size, seconds):
  """An iteration's row: progress, the episodes it finished, time, the update's metrics."""
  episodes = batches.episodes
  mean = lambda key: float(np.mean([e[key] for e in episodes])) if episodes else math.nan
  return dict(
      progress, steps_per_second=batch_size / seconds, episodes=len(episodes),
      episode_return=mean('episode_return'), rotation_rad=mean('rotation_rad'),
      rotation_fingertips_rad=mean('rotation_fingertips_rad'), drop_rate=mean('dropped'),
      episode_length=mean('steps'), regrasps=mean('regrasps'), collect_s=batches.collect_s,
      learn_s=seconds - batches.wait_s, divergences=sum(e['diverged'] for e in episodes),
      worker_restarts=batches.restarts, worker_nodes=batches.nodes,
      learner_mb=resident_mb(), worker_mb=batches.worker_mb, **learner_metrics)


class MetricsCSV(loggers.Logger):
  """One row per iteration, appended; on resume, rows after the checkpoint are dropped.

  The file is written whole once, atomically, when the run starts or
  resumes; then each row is appended and synced. A row cut short by a kill
  is dropped on resume with the others after the checkpoint.
  """

  def __init__(self, path, resume_iteration=None):
    self._path = pathlib.Path(path)
    rows = []
    if resume_iteration is not None and self._path.exists():
      rows = [{k: r.get(k, '') for k in COLUMNS} for r in read(self._path)
              if None not in r.values() and int(r['iteration']) <= resume_iteration]
    out = io.StringIO()
    writer = csv.DictWriter(out, COLUMNS)
    writer.writeheader()
    writer.writerows(rows)
    atomic.write_bytes(self._path, out.getvalue().encode())

  def write(self, data):
    out = io.StringIO()
    csv.DictWriter(out, COLUMNS).writerow({k: data.get(k, '') for k in COLUMNS})
    with open(self._path, 'a', newline='') as f:
      f.write(out.getvalue())
      f.flush()
      os.fsync(f.fileno())

  def close(self):
    pass


def read(path):
  with open(path, newline='') as f:
    return list(csv.DictReader(f))


def episode_seconds(config):
  """The length of a PPOConfig's training episodes: its cut, or the task's own."""
  return config.training_episode_seconds or task_module.TIME_LIMIT


def click_threshold(episode_seconds):
  """Radians per training episode that mark the click: a turn per 30 s, at least half a turn.

  A twist-and-hold turns the object about 2 rad before the fingers run out of
  range, however long the episode; only a gait passes half a turn in one.
  """
  return max(math.pi, 2 * math.pi * episode_seconds / task_module.TIME_LIMIT)


def plot(csv_path, png_path, title, episode_seconds):
  """Writes the learning curve: return and radians turned per training episode vs steps."""
  import matplotlib  # pylint: disable=g-import-not-at-top
  matplotlib.use('Agg')
  from matplotlib import pyplot  # pylint: disable=g-import-not-at-top
  rows = [r for r in read(csv_path) if r['episode_return'] not in ('', 'nan')]
  steps = [int(r['env_steps']) / 1e6 for r in rows]
  figure, (top, bottom) = pyplot.subplots(2, 1, figsize=(7, 6), sharex=True)
  for axis, key, label in ((top, 'episode_return', 'episode return'),
                           (bottom, 'rotation_rad',
                            f'radians turned per {episode_seconds:g} s episode')):
    values = [float(r[key]) for r in rows]
    axis.plot(steps, values, alpha=0.3, color='tab:blue')
    axis.plot(steps, smooth(values), color='tab:blue')
    axis.set_ylabel(label)
    axis.grid(alpha=0.3)
  # Runs older than this column leave it empty.
  tips = [(x, float(r['rotation_fingertips_rad'])) for x, r in zip(steps, rows)
          if r.get('rotation_fingertips_rad') not in (None, '', 'nan')]
  if tips:
    bottom.plot([x for x, _ in tips], smooth([v for _, v in tips]), color='tab:green',
                label='... by fingertips only')
  bottom.axhline(click_threshold(episode_seconds), color='tab:red', ls='--', lw=1,
                 label='the click')
  bottom.legend(loc='upper left')
  bottom.set_xlabel('environment steps (millions)')
  top.set_title(title)
  figure.tight_layout()
  buffer = io.BytesIO()
  figure.savefig(buffer, format='png', dpi=100)
  pyplot.close(figure)
  atomic.write_bytes(png_path, buffer.getvalue())


def smooth(values, window=20):
  """The running mean over the last `window` values."""
  out, total = [], 0.0
  for i, v in enumerate(values):
    total += v
    if i >= window:
      total -= values[i - window]
    out.append(total / min(i + 1, window))
  return out
