"""Atomic checkpoints of a run that hold only data: the learner's state plus counters.

A checkpoint is one `.npz` file: its arrays, and the structure that nests them
(dicts, lists and plain numbers) as JSON. Loading one never runs code
(`np.load` without pickles); whoever restores a learner's state puts its
arrays back into the learner's own structure. Runs written with pickles are
converted once by `agents/convert_checkpoints.py`, and a pickle is refused.
"""

import io
import json
import pathlib
import re

import numpy as np

from dmgait import atomic

_NAME = re.compile(r'checkpoint_(\d+)\.npz$')
_STRUCTURE = '__structure__'
_CONVERT = 'convert it once, if you trust it, with: python agents/convert_checkpoints.py {}'


class CheckpointError(Exception):
  """A run directory or checkpoint that cannot be used, with the reason."""


def _encode(tree, arrays):
  """`tree` as JSON-able structure, its arrays (numpy's, and numpy scalars) moved to `arrays`."""
  if isinstance(tree, dict):
    return {'dict': {str(k): _encode(v, arrays) for k, v in tree.items()}}
  if isinstance(tree, (list, tuple)):  # NamedTuples too: their fields, in order.
    return {'list': [_encode(v, arrays) for v in tree]}
  if tree is None or isinstance(tree, (bool, int, float, str)):
    return {'value': tree}
  array = np.asarray(tree)
  if array.dtype == object:
    raise TypeError(f'a checkpoint holds arrays and plain numbers, not {type(tree).__name__}')
  name = f'a{len(arrays)}'
  arrays[name] = array
  return {'array': name}


def _decode(node, arrays):
  (kind, value), = node.items()
  if kind == 'dict':
    return {k: _decode(v, arrays) for k, v in value.items()}
  if kind == 'list':
    return [_decode(v, arrays) for v in value]
  return arrays[value] if kind == 'array' else value


def to_bytes(state):
  """`state` (dicts, lists, tuples, arrays and plain numbers) as the bytes of an .npz file."""
  arrays = {}
  structure = json.dumps(_encode(state, arrays)).encode()
  buffer = io.BytesIO()
  np.savez(buffer, **{_STRUCTURE: np.frombuffer(structure, np.uint8)}, **arrays)
  return buffer.getvalue()


def save(directory, iteration, state, keep=3):
  """Saves `state` as iteration `iteration` and deletes all but the last `keep`."""
  directory = pathlib.Path(directory)
  directory.mkdir(parents=True, exist_ok=True)
  atomic.write_bytes(directory / f'checkpoint_{iteration:07d}.npz', to_bytes(state))
  for old in list_checkpoints(directory)[:-keep]:
    old.unlink()


def list_checkpoints(directory):
  paths = [p for p in pathlib.Path(directory).glob('checkpoint_*.npz') if _NAME.search(p.name)]
  return sorted(paths, key=lambda p: int(_NAME.search(p.name).group(1)))


def load(path):
  """Loads one checkpoint file, or raises CheckpointError saying why not.

  Tuples and NamedTuples come back as lists.
  """
  path = pathlib.Path(path)
  if not path.is_file():
    raise CheckpointError(f'no checkpoint file {path}')
  with open(path, 'rb') as f:
    if f.read(1) == b'\x80':  # Pickle's first byte: loading it could run code.
      raise CheckpointError(f'checkpoint {path} is a pickle, which could run code if loaded; '
                            + _CONVERT.format(path.parent.parent))
  try:
    with np.load(path, allow_pickle=False) as stored:
      arrays = {name: stored[name] for name in stored.files}
    state = _decode(json.loads(arrays.pop(_STRUCTURE).tobytes()), arrays)
    if not isinstance(state, dict) or 'learner' not in state or 'iteration' not in state:
      raise ValueError('not a dmgait checkpoint')
  except Exception as e:  # Truncated, foreign or garbage: all unusable.
    raise CheckpointError(f'checkpoint {path} is corrupt ({e})') from None
  return state


def load_latest(directory):
  """The newest checkpoint in `directory`, or CheckpointError."""
  found = list_checkpoints(directory)
  if not found:
    if list(pathlib.Path(directory).glob('checkpoint_*.pkl')):
      raise CheckpointError(f'{directory} holds pickled checkpoints, which could run code if '
                            'loaded; ' + _CONVERT.format(pathlib.Path(directory).parent))
    raise CheckpointError(f'no checkpoint in {directory}')
  return load(found[-1])
