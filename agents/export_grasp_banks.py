"""Writes the grasp banks that ship with the package (`grasp_bank.shipped_dir`).

    python agents/export_grasp_banks.py [--out dmgait/grasps]

For each task of the paper's objects, the bank of its default options (what `suite.load`
uses), of its training options (`loading.TRAINING_TASK_KWARGS`, what
`run_ppo.py` uses) and of training over random hand orientations
(`--hand_orientation random`), taken from the cache or built there first. The directory is
emptied of other banks: it holds exactly these.
"""

import pathlib

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app
from absl import flags

from agents.ppo import loading
from dmgait import grasp_bank
from dmgait import objects

_OUT = flags.DEFINE_string('out', str(grasp_bank.shipped_dir()), 'Directory to write them to.')


def shipped_options():
  """(task, task options) of every bank that ships: the reorient tasks share the z tasks'."""
  from dmgait.suite import hand  # pylint: disable=g-import-not-at-top
  return [(f'gait_{shape}_{axis}', options) for shape in objects.SHAPES for axis in hand.AXES
          for options in ({}, loading.training_task_kwargs({}),
                          loading.training_task_kwargs(dict(hand_orientation='random')))]


def bank_of(task, task_kwargs):
  """(file name, key, bank) of the grasps `task` resets to under `task_kwargs`."""
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  env = suite.load('hand', task, task_kwargs=task_kwargs)
  try:
    env.reset()
    sampler = env.task.initializer
    key = sampler.bank_key
    return pathlib.Path(sampler.bank_path(key)).name, key, sampler.bank
  finally:
    env.close()


def main(argv):
  del argv
  out = pathlib.Path(_OUT.value)
  cli.check_output(out, '--out')
  out.mkdir(exist_ok=True)
  written = set()
  for task, task_kwargs in shipped_options():
    name, key, bank = bank_of(task, task_kwargs)
    grasp_bank.save(out / name, key, bank)
    written.add(name)
    what = task_kwargs.get('hand_orientation', 'default') if task_kwargs else 'default'
    print(f'{task:24s} {what if what != "up" else "training":8s} {name}')
  for stale in set(p.name for p in out.glob('*.npz')) - written:
    (out / stale).unlink()
  print(f'{len(written)} banks in {out}')


if __name__ == '__main__':
  app.run(main)
