"""Trains a finger-gaiting policy with PPO: Ray workers running Acme loops, one learner.

    python agents/run_ppo.py --task gait_sphere_z --num_steps 5000000

Writes into --run_dir: config.json, metrics.csv (one row per iteration),
learning_curve.png and checkpoints/ (atomic, the last few kept). --resume
continues a run exactly where its last checkpoint left it. PPO's flags are
the fields of `agents/ppo/config.py`'s PPOConfig, which documents each.
"""

import os
import pathlib
import sys

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app
from absl import flags

from agents.ppo import config as config_module
from agents.ppo import training
from dmgait.policies import inputs

_TASK = flags.DEFINE_string('task', 'gait_sphere_z', 'Task of the hand domain.')
_TASK_KWARGS = flags.DEFINE_string('task_kwargs', '{}', 'The task\'s options, as suite.load\'s task_kwargs in JSON, e.g. \'{"init": "fixed"}\'; training\'s own defaults are agents.ppo.loading.TRAINING_TASK_KWARGS.')
_HAND_ORIENTATION = flags.DEFINE_string('hand_orientation', None, 'How the hand is mounted: up, sideways (palm vertical), down, random (each episode), or its turn in the world as JSON, a rotation matrix or a unit quaternion (w, x, y, z); default the --task_kwargs\' (up).')
_RANDOMIZATION = flags.DEFINE_enum('randomization', None, ['none', 'train', 'held_out'], 'Physics drawn each episode (dmgait.randomization), over the --task_kwargs\' (none); a dict of ranges goes in --task_kwargs.')
_NUM_STEPS = flags.DEFINE_integer('num_steps', 5_000_000, 'Environment steps to train for, in all; with --resume, default the run\'s own.')
_NUM_WORKERS = flags.DEFINE_integer('num_workers', os.cpu_count(), 'Ray workers collecting experience.')
_SEED = flags.DEFINE_integer('seed', 0, 'Seed of the networks, the workers and their episodes.')
_RUN_DIR = flags.DEFINE_string('run_dir', None, 'Where the run lives; default runs/<task>.')
_RESUME = flags.DEFINE_bool('resume', False, 'Continue the run in --run_dir from its last checkpoint.')
_INIT_FROM = flags.DEFINE_string('init_from', '', 'Start from another run\'s last networks and normalisers (the same observations and networks); config.json records it.')
_RAY_ADDRESS = flags.DEFINE_string('ray_address', None, 'An existing Ray cluster; default a local one.')
_CHECKPOINT_EVERY = flags.DEFINE_integer('checkpoint_every', 20, 'Iterations between checkpoints.')
config_module.define_flags(finger_shared=None)  # None: shared where the hand's symmetry holds.
flags.adopt_module_key_flags(config_module)  # PPO's flags in --help.


def make_config(axis):
  """The PPOConfig of the flags, for a task about `axis`."""
  return config_module.from_flags(finger_shared=inputs.finger_shared_for(
      flags.FLAGS.finger_shared, axis, _TASK.value))


def main(argv):
  del argv  # Unused.
  run_dir = pathlib.Path(_RUN_DIR.value or f'runs/{_TASK.value}')
  cli.check_counts(num_steps=_NUM_STEPS.value, num_workers=_NUM_WORKERS.value,
                   checkpoint_every=_CHECKPOINT_EVERY.value)
  for given in (_HAND_ORIENTATION, _RANDOMIZATION):
    if _RESUME.value and given.value is not None:
      cli.fail(f'--{given.name} is the run\'s own on --resume (config.json records it)')
  try:
    if _RESUME.value:
      run = training.resume(run_dir, _NUM_STEPS.value if flags.FLAGS['num_steps'].present else None)
    else:
      task_kwargs = cli.randomization(_RANDOMIZATION.value, cli.hand_orientation(
          _HAND_ORIENTATION.value, cli.task_kwargs(_TASK_KWARGS.value)))
      run = training.new(run_dir, _TASK.value, task_kwargs, _SEED.value,
                         _NUM_STEPS.value, _NUM_WORKERS.value, _INIT_FROM.value)
    builder = training.prepare(run, make_config)
    stopped = training.train(run, builder, _RAY_ADDRESS.value, _CHECKPOINT_EVERY.value)
  except training.RunError as e:
    cli.fail(e)
  except KeyboardInterrupt:
    cli.fail(f'interrupted: {run_dir} goes on from its last checkpoint with --resume')
  if stopped is not None:
    print(f'interrupted: checkpointed iteration {stopped}; go on with python agents/run_ppo.py '
          f'--run_dir {run_dir} --resume', file=sys.stderr)
    sys.exit(130)


if __name__ == '__main__':
  app.run(main)
