"""Converts runs' pickled checkpoints to the data-only format, once.

    python agents/convert_checkpoints.py runs/mine/sphere [more run directories]

Loading a pickle can run whatever code it holds, so convert only runs you
trust (your own, or ones you made). Each checkpoints/checkpoint_<n>.pkl becomes
checkpoint_<n>.npz beside it, with the same state, and the pickle goes.
"""

import pathlib
import pickle

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app

from agents.ppo import checkpoints
from dmgait import atomic


def convert(run_dir):
  """Converts `run_dir`'s pickled checkpoints; returns how many."""
  pickled = sorted((pathlib.Path(run_dir) / 'checkpoints').glob('checkpoint_*.pkl'))
  for path in pickled:
    with open(path, 'rb') as f:
      state = pickle.load(f)  # The user vouches for this run.
    atomic.write_bytes(path.with_suffix('.npz'), checkpoints.to_bytes(state))
    checkpoints.load(path.with_suffix('.npz'))  # Reads back as data, or raises.
    path.unlink()
  return len(pickled)


def main(argv):
  if len(argv) < 2:
    cli.fail('usage: python agents/convert_checkpoints.py RUN_DIR [RUN_DIR ...]')
  for run_dir in argv[1:]:
    if not (pathlib.Path(run_dir) / 'checkpoints').is_dir():
      cli.fail(f'{run_dir} is not a run directory of agents/run_ppo.py (no checkpoints/)')
  for run_dir in argv[1:]:
    try:
      count = convert(run_dir)
    except (OSError, pickle.UnpicklingError, EOFError, checkpoints.CheckpointError) as e:
      cli.fail(f'{run_dir}: {e}')
    print(f'{run_dir}: {count} checkpoint{"" if count == 1 else "s"} converted')


if __name__ == '__main__':
  app.run(main)
