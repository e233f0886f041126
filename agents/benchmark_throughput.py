"""Measures PPO throughput: 2 Ray workers against 1, against the ceiling, and where time goes.

    python agents/benchmark_throughput.py --iterations 5 --rounds 3

Each setting runs the real training loop (Ray workers, Acme loops, the learner)
for a few iterations after one warm-up iteration (JIT compilation, grasp banks)
and reports environment steps per second of wall time. The ceiling is the
same workers, on their cores at once, stepping their environments under the
policy's sampled actions with nothing else (`Worker.step_rate`); an
iteration's time is split into stepping at that rate, what the Acme loop,
the metrics and PPO's bookkeeping add, the learner, and the rest (Ray's
transport, waiting for the slower worker). The learner's share is
the time the loop spends outside waiting for the workers, the learner's update
above all, over the whole iteration; with --policy_lag 1 the workers collect
during the update, so that share overlaps their collecting. A shared
machine's speed drifts between measurements a minute apart, so each of the
--rounds measures 1 worker and then 2, and the report gives medians over the
rounds (for the ratios, the median of each round's ratio).

    taskset -c 1 python agents/benchmark_throughput.py --update_only --hidden_sizes 16,16

times the learner's jitted update alone on a batch of the loop's shape, no
workers: its wall and CPU time per update (under `taskset`, one core's
work), to see what in the update costs what.
"""

import os
import resource
import statistics
import time

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import ray

from agents.ppo import builder as builder_module
from agents.ppo import cluster
from agents.ppo import collection
from agents.ppo import config as config_module
from agents.ppo import loading
from dmgait import suite
from dmgait.policies import inputs

_TASK = flags.DEFINE_string('task', 'gait_sphere_z', 'Task to collect on.')
_ITERATIONS = flags.DEFINE_integer('iterations', 5, 'Timed iterations per setting.')
_ROUNDS = flags.DEFINE_integer('rounds', 3, 'Times to measure 1 worker and then 2; the report gives the medians.', lower_bound=1)
_TWO_NODES = flags.DEFINE_bool('two_nodes', False, 'Also time 2 workers on a Ray cluster of two one-CPU nodes on 127.0.0.1, in each round, against one node with both CPUs.')
_UPDATE_ONLY = flags.DEFINE_bool('update_only', False, 'Time only the learner\'s jitted update (wall and CPU seconds per update), on a batch of the loop\'s shape, without workers.')
# PPO's flags, as in run_ppo.py: the update's cost grows with its passes and widths.
config_module.define_flags(finger_shared=None)



def measure(num_workers, config, sizes):
  """Env steps/s, shares of wall time learning and not collecting, steps/s collecting, s per update."""
  builder = builder_module.PPOBuilder(config, sizes, _TASK.value, loading.TRAINING_TASK_KWARGS, 0,
                                      num_workers)
  batches = builder.make_batches(lambda: learner)
  batches.workers = builder.make_workers()
  learner = builder.make_learner(batches)
  steps = seconds = learn = collect = 0.0
  for iteration in range(_ITERATIONS.value + 1):
    start = time.time()
    learner.step()
    if iteration:  # The first iteration loads the grasp banks: not timed.
      learn += time.time() - start - batches.wait_s
      collect += batches.collect_s
      seconds += time.time() - start
      steps += num_workers * config.unroll_length
  # The ceiling: each worker stepping its environment under the same policy, nothing else.
  variables = collection.actor_variables(learner)
  rates = ray.get([w.step_rate.remote(variables, _ITERATIONS.value * config.unroll_length)
                   for w in batches.workers])
  for worker in batches.workers:
    ray.kill(worker)
  return dict(rate=steps / seconds, learner=learn / seconds,
              idle=max(0.0, 1.0 - collect / seconds), collecting=steps / collect,
              update=learn / _ITERATIONS.value, ceiling=sum(rate for rate, _ in rates),
              env_step=statistics.mean(step for _, step in rates),
              per_core=statistics.mean(rate for rate, _ in rates))


def measure_update(config, sizes, num_workers):
  """Median wall and CPU seconds of the jitted update of one batch, over the --rounds."""
  from agents.ppo import learning  # pylint: disable=g-import-not-at-top
  import jax  # pylint: disable=g-import-not-at-top
  import numpy as np  # pylint: disable=g-import-not-at-top
  learner = learning.PPOLearner(
      builder_module.PPOBuilder(config, sizes, _TASK.value, loading.TRAINING_TASK_KWARGS, 0,
                                num_workers).make_networks(),
      config, sizes.observation, 0, iter(()), policy_input_size=sizes.policy)
  size = num_workers * config.unroll_length
  rng = np.random.RandomState(0)
  batch = dict(observation=rng.standard_normal((size, sizes.observation)),
               action=0.1 * rng.standard_normal((size, sizes.action)),
               log_prob=rng.standard_normal(size), advantage=rng.standard_normal(size),
               target=rng.standard_normal(size))
  batch = {k: v.astype(np.float32) for k, v in batch.items()}
  state = jax.block_until_ready(learner._update(learner._state, batch)[0])  # Compiles.
  wall, cpu = [], []
  for _ in range(_ROUNDS.value):
    start, used = time.perf_counter(), resource.getrusage(resource.RUSAGE_SELF)
    for _ in range(_ITERATIONS.value):
      state = jax.block_until_ready(learner._update(state, batch)[0])
    now = resource.getrusage(resource.RUSAGE_SELF)
    wall.append((time.perf_counter() - start) / _ITERATIONS.value)
    cpu.append((now.ru_utime + now.ru_stime - used.ru_utime - used.ru_stime)
               / _ITERATIONS.value)
  return statistics.median(wall), statistics.median(cpu)


def main(argv):
  del argv  # Unused.
  try:
    probe = suite.load('hand', _TASK.value,
                       task_kwargs=loading.training_task_kwargs(dict(init='fixed')))
    config = config_module.from_flags(finger_shared=inputs.finger_shared_for(
        flags.FLAGS.finger_shared, probe.task.axis, _TASK.value))
    for num_workers in (1, 2):
      config.check_batch(num_workers)
  except ValueError as e:
    cli.fail(e)
  sizes = builder_module.environment_sizes(probe, config)
  probe.close()
  if _UPDATE_ONLY.value:
    workers = 2
    wall, cpu = measure_update(config, sizes, workers)
    print(f'update of {workers * config.unroll_length} samples ({workers} workers\' segments), '
          f'{"finger-shared policy" if config.finger_shared else "one MLP"}, '
          f'{"-".join(map(str, config.hidden_sizes))} wide, {config.num_epochs} passes of '
          f'{config.num_minibatches} minibatches, on {len(os.sched_getaffinity(0))} CPUs: '
          f'{wall * 1e3:.1f} ms wall, {cpu * 1e3:.1f} ms CPU (median of {_ROUNDS.value} rounds '
          f'of {_ITERATIONS.value})')
    return
  rounds = []
  for _ in range(_ROUNDS.value):
    cluster.start(None, os.cpu_count())
    rounds.append([measure(n, config, sizes) for n in (1, 2)])
    ray.shutdown()
    if _TWO_NODES.value:
      with cluster.loopback_cluster(2) as address:
        cluster.start(address, 2)
        rounds[-1].append(measure(2, config, sizes))
        ray.shutdown()
  one, two = ({key: statistics.median(r[n][key] for r in rounds) for key in rounds[0][n]}
              for n in (0, 1))
  print(f'{_TASK.value}, {os.cpu_count()} CPUs, {_ROUNDS.value} rounds of '
        f'{_ITERATIONS.value} iterations of '
        f'{config.unroll_length} steps per worker, '
        f'{"finger-shared policy" if config.finger_shared else "one MLP"}, '
        f'{"-".join(map(str, config.hidden_sizes))} wide, {config.num_epochs} passes of '
        f'{config.num_minibatches} minibatches, policy lag {config.policy_lag}:')
  for name, m in (('1 worker ', one), ('2 workers', two)):
    print(f'  {name}: {m["rate"]:7.0f} env steps/s, learner {m["learner"]:.1%} of wall time '
          f'({m["update"]:.3g} s per iteration), workers idle {m["idle"]:.1%}')
  # The workers' own collecting time: how the actors scale, the learner aside.
  for label, key in (('', 'rate'), ('collecting: ', 'collecting')):
    ratios = [r[1][key] / r[0][key] for r in rounds]
    print(f'  {label}2 workers / 1 worker = {statistics.median(ratios):.2f} '
          f'(rounds: {", ".join(f"{x:.2f}" for x in ratios)})')
  # Against the ceiling: the two workers' steps/s under the policy with nothing else.
  ratios = [r[1]['rate'] / r[1]['ceiling'] for r in rounds]
  step_s, core_s = two['env_step'], 1.0 / two['per_core']
  print(f'  ceiling: {two["ceiling"]:7.0f} env steps/s, 2 workers stepping under the policy\'s '
        f'sampled actions and nothing else (a step {core_s * 1e6:.0f} us: env.step '
        f'{step_s * 1e6:.0f} us, inference {(core_s - step_s) * 1e6:.0f} us)')
  print(f'  training / ceiling = {statistics.median(ratios):.2f} '
        f'(rounds: {", ".join(f"{x:.2f}" for x in ratios)})')
  stepping = two['rate'] / two['ceiling']  # Of an iteration's wall time, at the ceiling.
  collecting = two['rate'] / two['collecting']
  rest = (f'the learner {two["learner"]:.1%}, transport and waiting '
          f'{1 - collecting - two["learner"]:.1%}' if not config.policy_lag else
          f'transport and waiting {1 - collecting:.1%} (the learner runs during collecting, '
          'on the same cores)')
  print(f'  a 2-worker iteration: stepping at the ceiling {stepping:.1%}, the Acme loop, '
        f'metrics and PPO bookkeeping {collecting - stepping:.1%}, {rest}')
  if _TWO_NODES.value:
    for label, key in (('', 'rate'), ('collecting: ', 'collecting')):
      ratios = [r[2][key] / r[1][key] for r in rounds]
      print(f'  {label}2 workers on two 1-CPU nodes / on one 2-CPU node = '
            f'{statistics.median(ratios):.2f} (rounds: {", ".join(f"{x:.2f}" for x in ratios)})')


if __name__ == '__main__':
  app.run(main)
