"""Atomic checkpoints of a run: the learner's state plus counters, last few kept."""

import pathlib
import pickle
import re

from dmgait import atomic

_NAME = re.compile(r'checkpoint_(\d+)\.pkl$')


class CheckpointError(Exception):
  """A run directory or checkpoint that cannot be used, with the reason."""


def save(directory, iteration, state, keep=3):
  """Saves `state` as iteration `iteration` and deletes all but the last `keep`."""
  directory = pathlib.Path(directory)
  directory.mkdir(parents=True, exist_ok=True)
  atomic.write_bytes(directory / f'checkpoint_{iteration:07d}.pkl', pickle.dumps(state))
  for old in list_checkpoints(directory)[:-keep]:
    old.unlink()


def list_checkpoints(directory):
  paths = [p for p in pathlib.Path(directory).glob('checkpoint_*.pkl') if _NAME.search(p.name)]
  return sorted(paths, key=lambda p: int(_NAME.search(p.name).group(1)))


def load(path):
  """Loads one checkpoint file, or raises CheckpointError saying why not."""
  path = pathlib.Path(path)
  if not path.is_file():
    raise CheckpointError(f'no checkpoint file {path}')
  try:
    with open(path, 'rb') as f:
      state = pickle.load(f)
    if not isinstance(state, dict) or 'learner' not in state or 'iteration' not in state:
      raise ValueError('not a dmgait checkpoint')
  except Exception as e:  # Truncated, foreign or garbage: all unusable.
    raise CheckpointError(f'checkpoint {path} is corrupt ({e})') from None
  return state


def load_latest(directory):
  """The newest checkpoint in `directory`, or CheckpointError."""
  found = list_checkpoints(directory)
  if not found:
    raise CheckpointError(f'no checkpoint in {directory}')
  return load(found[-1])
