"""Measures PPO throughput: 2 Ray workers against 1, and the learner's share of time.

    python agents/benchmark_throughput.py --iterations 5 --rounds 3

Each setting runs the real training loop (Ray workers, Acme loops, the learner)
for a few iterations after one warm-up iteration (JIT compilation, grasp banks)
and reports environment steps per second of wall time. The learner's share is
the time the loop spends outside waiting for the workers, the learner's update
above all, over the whole iteration; with --policy_lag 1 the workers collect
during the update, and the share is what of it they did not hide. A shared
machine's speed drifts between measurements a minute apart, so each of the
--rounds measures 1 worker and then 2, and the report gives medians over the
rounds (for the ratios, the median of each round's ratio).
"""

import os
import pathlib
import statistics
import sys
import time

os.environ.setdefault('MUJOCO_GL', 'osmesa')
os.environ.setdefault('XLA_FLAGS', '--xla_cpu_multi_thread_eigen=false '
                      'intra_op_parallelism_threads=1')
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))

from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import ray

from agents.ppo import collection
from agents.ppo import config as config_module
from agents.ppo import fingers
from agents.ppo import learning
from agents.ppo import networks as networks_module
from dmgait import suite

_TASK = flags.DEFINE_string('task', 'gait_sphere_z', 'Task to collect on.')
_ITERATIONS = flags.DEFINE_integer('iterations', 5, 'Timed iterations per setting.')
_ROUNDS = flags.DEFINE_integer('rounds', 3, 'Times to measure 1 worker and then 2; the report gives the medians.', lower_bound=1)
_UNROLL_LENGTH = flags.DEFINE_integer('unroll_length', 2048, 'Steps per worker per iteration.')
_FINGER_SHARED = flags.DEFINE_bool('finger_shared', None, 'Time the finger-shared policy (z-axis tasks only), or with --nofinger_shared one MLP for the hand. Default: as run_ppo.py, on for z-axis tasks, off for the others.')
_DEFAULTS = config_module.PPOConfig()
# The update's cost grows with its passes and the networks' widths: what to time.
_NUM_EPOCHS = flags.DEFINE_integer('num_epochs', _DEFAULTS.num_epochs, 'Passes over each batch, as in run_ppo.py.')
_NUM_MINIBATCHES = flags.DEFINE_integer('num_minibatches', _DEFAULTS.num_minibatches, 'Minibatches per pass, as in run_ppo.py.')
_POLICY_LAG = flags.DEFINE_integer('policy_lag', _DEFAULTS.policy_lag, 'Collect, then learn (0), or collect the next batch while learning (1), as in run_ppo.py.')
_HIDDEN_SIZES = flags.DEFINE_list('hidden_sizes', [str(h) for h in _DEFAULTS.hidden_sizes], 'MLP widths, as in run_ppo.py.')
_BFLOAT16_MATMULS = flags.DEFINE_bool('bfloat16_matmuls', _DEFAULTS.bfloat16_matmuls, 'The MLPs\' matmuls in bfloat16, as in run_ppo.py.')


def measure(num_workers, config, task_kwargs, size, actions):
  """Env steps/s, shares of wall time learning and not collecting, steps/s collecting, s per update."""
  workers = [collection.RemoteWorker.remote(_TASK.value, task_kwargs, config, 0, i)
             for i in range(num_workers)]
  nets = networks_module.make_networks(actions, config.hidden_sizes, config.initial_log_std,
                                       finger_shared=config.finger_shared,
                                       bfloat16=config.bfloat16_matmuls)
  batches = collection.Batches(
      workers, lambda: collection.actor_variables(learner), 0, config.policy_lag)
  learner = learning.PPOLearner(nets, config, size, seed=0, iterator=batches)
  steps = seconds = learn = collect = 0.0
  for iteration in range(_ITERATIONS.value + 1):
    start = time.time()
    learner.step()
    if iteration:  # The first iteration compiles and loads: not timed.
      learn += time.time() - start - batches.wait_s
      collect += batches.collect_s
      seconds += time.time() - start
      steps += num_workers * config.unroll_length
  for worker in workers:
    ray.kill(worker)
  return dict(rate=steps / seconds, learner=learn / seconds,
              idle=max(0.0, 1.0 - collect / seconds), collecting=steps / collect,
              update=learn / _ITERATIONS.value)


def main(argv):
  del argv  # Unused.
  try:
    collection.check_policy_lag(_POLICY_LAG.value)
  except ValueError as e:
    sys.exit(f'error: {e}')
  if _UNROLL_LENGTH.value % _NUM_MINIBATCHES.value:
    sys.exit(f'error: --unroll_length ({_UNROLL_LENGTH.value}) must divide into '
             f'--num_minibatches ({_NUM_MINIBATCHES.value}) minibatches')
  task_kwargs = dict(drop_penalty=50.0)
  try:
    probe = suite.load('hand', _TASK.value, task_kwargs=dict(task_kwargs, init='fixed'))
    finger_shared = fingers.finger_shared_for(_FINGER_SHARED.value, probe.task.axis, _TASK.value)
  except ValueError as e:
    sys.exit(f'error: {e}')
  size = collection.flat_size(probe, collection.observation_keys(probe))
  actions = probe.action_spec().shape[0]
  probe.close()
  ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False,
           logging_level='ERROR')
  config = config_module.PPOConfig(
      unroll_length=_UNROLL_LENGTH.value, num_epochs=_NUM_EPOCHS.value,
      num_minibatches=_NUM_MINIBATCHES.value, policy_lag=_POLICY_LAG.value,
      hidden_sizes=tuple(int(h) for h in _HIDDEN_SIZES.value),
      bfloat16_matmuls=_BFLOAT16_MATMULS.value, finger_shared=finger_shared)
  rounds = [[measure(n, config, task_kwargs, size, actions) for n in (1, 2)]
            for _ in range(_ROUNDS.value)]
  one, two = ({key: statistics.median(r[n][key] for r in rounds) for key in rounds[0][n]}
              for n in (0, 1))
  print(f'{_TASK.value}, {os.cpu_count()} CPUs, {_ROUNDS.value} rounds of '
        f'{_ITERATIONS.value} iterations of '
        f'{config.unroll_length} steps per worker, '
        f'{"finger-shared policy" if config.finger_shared else "one MLP"}, '
        f'{"-".join(map(str, config.hidden_sizes))} wide, {config.num_epochs} passes of '
        f'{config.num_minibatches} minibatches, policy lag {config.policy_lag}'
        f'{", bfloat16 matmuls" if config.bfloat16_matmuls else ""}:')
  for name, m in (('1 worker ', one), ('2 workers', two)):
    print(f'  {name}: {m["rate"]:7.0f} env steps/s, learner {m["learner"]:.1%} of wall time '
          f'({m["update"]:.3g} s per iteration), workers idle {m["idle"]:.1%}')
  # The workers' own collecting time: how the actors scale, the learner aside.
  for label, key in (('', 'rate'), ('collecting: ', 'collecting')):
    ratios = [two_r[key] / one_r[key] for one_r, two_r in rounds]
    print(f'  {label}2 workers / 1 worker = {statistics.median(ratios):.2f} '
          f'(rounds: {", ".join(f"{x:.2f}" for x in ratios)})')
  ray.shutdown()


if __name__ == '__main__':
  app.run(main)
