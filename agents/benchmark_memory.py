"""Measures resident memory over a long run: the learner's and the largest worker's.

    python agents/benchmark_memory.py --num_steps 1000000

Runs the real training loop (the parts `run_ppo.py` builds, without
checkpoints) and prints both processes' resident memory at every tenth of the
run, then the growth from the end of the warm-up (the first tenth) to the end.
A leak shows as growth that keeps rising; a run's metrics.csv logs the same
two numbers every iteration (`learner_mb`, `worker_mb`).
"""

import os

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags

from agents.ppo import builder as builder_module
from agents.ppo import cluster
from agents.ppo import config as config_module
from agents.ppo import loading
from agents.ppo import run_logs
from dmgait import suite
from dmgait.policies import inputs

_TASK = flags.DEFINE_string('task', 'gait_sphere_z', 'Task to train on.')
_NUM_STEPS = flags.DEFINE_integer('num_steps', 1_000_000, 'Environment steps to run.')
_NUM_WORKERS = flags.DEFINE_integer('num_workers', os.cpu_count(), 'Ray workers.')
config_module.define_flags(finger_shared=None)



def main(argv):
  del argv  # Unused.
  try:
    probe = suite.load('hand', _TASK.value, task_kwargs=loading.TRAINING_TASK_KWARGS)
    config = config_module.from_flags(finger_shared=inputs.finger_shared_for(
        flags.FLAGS.finger_shared, probe.task.axis, _TASK.value))
    builder = builder_module.PPOBuilder(
        config, builder_module.environment_sizes(probe, config), _TASK.value,
        loading.TRAINING_TASK_KWARGS, 0, _NUM_WORKERS.value)
  except ValueError as e:
    cli.fail(e)
  probe.reset()
  probe.close()
  cluster.start(None, _NUM_WORKERS.value)
  batches = builder.make_batches(lambda: learner)
  batches.workers = builder.make_workers()
  learner = builder.make_learner(batches)
  batch_size = _NUM_WORKERS.value * config.unroll_length
  iterations = -(-_NUM_STEPS.value // batch_size)
  marks = {max(1, round(iterations * tenth / 10)) for tenth in range(1, 11)}
  print(f'{_TASK.value}, {_NUM_WORKERS.value} workers, {iterations} iterations of '
        f'{batch_size} steps: resident MB')
  warm = None
  for iteration in range(1, iterations + 1):
    learner.step()
    if iteration in marks:
      sizes = (run_logs.resident_mb(), batches.worker_mb)
      warm = warm or sizes
      print(f'  {iteration * batch_size:>9,} steps: learner {sizes[0]:7.1f}, '
            f'worker {sizes[1]:7.1f}')
  for name, start, end in (('learner', warm[0], sizes[0]), ('worker', warm[1], sizes[1])):
    print(f'  {name} after warm-up: {end / start - 1:+.1%} ({start:.1f} -> {end:.1f} MB)')


if __name__ == '__main__':
  app.run(main)
