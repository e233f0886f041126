"""A bank of grasps on disk, built once and keyed by what it depends on.

A bank is an `.npz` of simulator states plus a key: a hash of the compiled model
and of the sampler's parameters. Loading checks the key; a bank with another key
is rebuilt, and a file that cannot be read is rebuilt with a warning. Writes go
to a temporary file that is renamed into place, so a reader never sees half a
bank and an interrupted build leaves the old file intact.

The banks of the paper's objects' tasks, under their default and training
options (palm up, and over random hand orientations), ship with the package
(`shipped_dir`, written by `agents/export_grasp_banks.py`), so a first
`suite.load` starts at once; one whose key no longer matches (another MuJoCo,
a changed model) is passed over and built into the cache as any other.
"""

import fcntl
import hashlib
import io
import json
import os
import pathlib
import warnings

import mujoco
import numpy as np

from dmgait import atomic

_ARRAYS = ('qpos', 'qvel', 'ctrl', 'contacts')  # Every bank has these; some more.


def cache_root() -> pathlib.Path:
  """dmgait's cache on disk: `$DMGAIT_CACHE`, or `~/.cache/dmgait`."""
  return pathlib.Path(os.environ.get('DMGAIT_CACHE') or pathlib.Path.home() / '.cache' / 'dmgait')


def default_dir() -> pathlib.Path:
  """Where grasp banks live: `grasps/` in the cache."""
  return cache_root() / 'grasps'


def shipped_dir() -> pathlib.Path:
  """Where the package's own banks lie, read-only: `grasps/` beside this module."""
  return pathlib.Path(__file__).parent / 'grasps'


def model_key(model: mujoco.MjModel, params: dict) -> str:
  """A hash of the compiled model's binary and of the sampler's parameters."""
  buffer = np.zeros(mujoco.mj_sizeModel(model), np.uint8)
  mujoco.mj_saveModel(model, None, buffer)
  digest = hashlib.sha256(buffer.tobytes())
  digest.update(json.dumps(params, sort_keys=True).encode())
  return digest.hexdigest()


def _read(path, key):
  """Returns the bank at `path` if it holds `key`, None if it holds another."""
  with np.load(path, allow_pickle=False) as bank:
    if str(bank['key']) != key:
      return None
    arrays = {name: bank[name] for name in bank.files if name not in ('key', 'attempts')}
    arrays['attempts'] = int(bank['attempts'])
  missing = set(_ARRAYS) - set(arrays)
  if missing:
    raise ValueError(f'no {sorted(missing)}')
  if not len(arrays['qpos']) or any(
      len(arrays[name]) != len(arrays['qpos']) for name in arrays if name != 'attempts'):
    raise ValueError('arrays of different lengths')
  return arrays


def save(path, key, bank):
  """Writes `bank` under `key` to `path`, atomically."""
  buffer = io.BytesIO()
  np.savez(buffer, key=np.array(key), **bank)
  atomic.write_bytes(path, buffer.getvalue())


def _load(path, key):
  """The bank at `path` for `key`, or None where there is none (or another, or a broken one)."""
  if not path.exists():
    return None
  try:
    return _read(path, key)
  except Exception as e:  # A truncated or foreign file: any read error.
    warnings.warn(f'Grasp bank {path} is unreadable ({e!r}); rebuilding it.')
    return None


def load_or_build(path, key, build):
  """Returns the bank at `path` for `key`, building and saving it if needed.

  A bank of the same name and key in `shipped_dir` is taken first.
  Processes that need the same missing bank build it once: the others wait
  for it (a lock beside it) and read it.

  Args:
    path: where the bank lives.
    key: what the bank must have been built from (`model_key`).
    build: a callable returning a dict with arrays `qpos`, `qvel`, `ctrl`,
      `contacts` (one row per grasp) and the int `attempts`.
  """
  path = pathlib.Path(path)
  for found in (shipped_dir() / path.name, path):
    bank = _load(found, key)
    if bank is not None:
      return bank
  path.parent.mkdir(parents=True, exist_ok=True)
  with open(path.with_suffix('.lock'), 'w') as lock:
    fcntl.flock(lock, fcntl.LOCK_EX)  # Released when the file closes, or the process dies.
    bank = _load(path, key)  # Built while this process waited.
    if bank is None:
      bank = build()
      save(path, key, bank)
  return bank
