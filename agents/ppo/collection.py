"""Parallel experience collection: one Acme EnvironmentLoop per Ray worker.

Each iteration every worker takes the learner's variables (`Batches` says
which), reseeds its environment and its action noise from (seed, worker,
iteration), resets, and runs episodes until it holds `unroll_length` steps;
the episode under way when
the budget runs out is cut (and bootstrapped by the actor). So an iteration's
data depends only on the variables and the seeds: a run resumed from a
checkpoint collects exactly what the uninterrupted run would have.
"""

import os
import signal
import threading
import time

from absl import logging

from acme import environment_loop
from acme.utils import counting
from acme.utils import loggers
import dm_env
import numpy as np
import ray

from agents.ppo import acting
from agents.ppo import run_logs
from dmgait import metrics
from dmgait import suite
from dmgait import wrappers


def iteration_seed(seed, worker, iteration):
  return int(np.random.SeedSequence([seed, worker, iteration]).generate_state(1)[0])


class StepBudget(wrappers.EnvironmentWrapper):
  """Ends the episode under way, as a cut (discount kept), when the budget is spent."""

  def __init__(self, environment):
    super().__init__(environment)
    self.remaining = 0
    self.cut = False  # Whether the budget, not the task, ended the episode.

  def reset(self):
    self.cut = False
    return self._environment.reset()

  def step(self, action):
    timestep = self._environment.step(action)
    self.remaining -= 1
    if self.remaining <= 0 and not timestep.last():
      self.cut = True
      timestep = timestep._replace(step_type=dm_env.StepType.LAST)
    return timestep


class ContinuedEpisodes(wrappers.EnvironmentWrapper):
  """Cuts episodes after `episode_steps`; while `continuing`, the next goes on from there.

  A cut ends its episode as a time limit would (discount kept: bootstrapped).
  While `continuing`, the next episode starts from the state the cut one left,
  without a reset, as long as the run of them stays within `chain_steps`; a
  drop ends the run. Each is an episode of its own to the metrics and GAE.
  """

  def __init__(self, environment, episode_steps, chain_steps):
    super().__init__(environment)
    self._episode_steps, self._chain_steps = episode_steps, chain_steps
    self.continuing = False
    self._steps = self._chain = 0
    self._cut = None  # The timestep that cut the last episode, if one did.

  def afresh(self):
    """The next episode starts from an initial state."""
    self._cut = None

  def reset(self):
    cut, self._cut = self._cut, None
    self._steps = 0
    if (self.continuing and cut is not None
        and self._chain + self._episode_steps <= self._chain_steps):
      return dm_env.restart(cut.observation)
    self._chain = 0
    return self._environment.reset()

  def step(self, action):
    timestep = self._environment.step(action)
    self._steps += 1
    self._chain += 1
    if timestep.last():  # A drop: the next episode starts afresh.
      self._cut = None
    elif self._steps >= self._episode_steps:
      timestep = self._cut = timestep._replace(step_type=dm_env.StepType.LAST)
    return timestep


def observation_keys(environment):
  """The policy's inputs: the hand's enabled observables, in a fixed order."""
  return tuple(sorted(k for k in environment.observation_spec() if k.startswith('hand/')))


def flat_size(environment, keys):
  """How many numbers the observations under `keys` hold, flattened and joined."""
  spec = environment.observation_spec()
  return sum(int(np.prod(spec[k].shape)) for k in keys)


def privileged_keys(environment, config):
  """The value's extra inputs: with `privileged_value`, all else the task observes."""
  if not config.privileged_value:
    return ()
  return tuple(sorted(k for k in environment.observation_spec() if not k.startswith('hand/')))


class Worker:
  """An environment, a PPO actor and the Acme loop between them."""

  def __init__(self, task, task_kwargs, config, seed, index, num_workers=1):
    os.environ.setdefault('MUJOCO_GL', 'osmesa')
    # Ctrl-C is the learner's to handle: it finishes the iteration, so a worker goes on.
    if threading.current_thread() is threading.main_thread():
      signal.signal(signal.SIGINT, signal.SIG_IGN)
    self._seed, self._index = seed, index
    # A divergence ends its episode, which is counted; the worker goes on.
    environment_kwargs = dict(raise_exception_on_physics_error=False)
    if config.continued_seconds:  # ContinuedEpisodes below cuts them.
      environment_kwargs['time_limit'] = float('inf')
    elif config.training_episode_seconds:  # Cut with discount 1: bootstrapped.
      environment_kwargs['time_limit'] = config.training_episode_seconds
    environment = suite.load('hand', task, task_kwargs=dict(task_kwargs, random=seed),
                             environment_kwargs=environment_kwargs)
    self._continued = None
    if config.continued_seconds:
      steps = lambda seconds: round(seconds / environment.control_timestep())
      self._continued = environment = ContinuedEpisodes(
          environment, steps(config.training_episode_seconds), steps(config.continued_seconds))
      # The iterations before this one collected `continued_from_steps`.
      batch_size = num_workers * config.unroll_length
      self._continued_from = -(-config.continued_from_steps // batch_size)
    self._bare = environment  # Without the metrics: for `step_rate`.
    self._env = metrics.PhysicalMetrics(environment)
    self._budget = StepBudget(self._env)
    keys = observation_keys(self._env) + privileged_keys(self._env, config)
    action_size = self._env.action_spec().shape[0]
    self._variables = acting.HeldVariables()  # Those the worker was sent.
    self._actor = acting.PPOActor(config, keys, action_size, self._variables, seed)
    self._loop = environment_loop.EnvironmentLoop(
        self._budget, self._actor, counter=counting.Counter(),
        logger=loggers.NoOpLogger(), should_update=False)
    self._config = config

  def collect(self, variables, iteration):
    """Returns one segment of `unroll_length` steps and its finished episodes."""
    start = time.time()
    self._variables.values = variables
    self._actor.update()
    seed = iteration_seed(self._seed, self._index, iteration)
    self._env.random_state.seed(seed)
    if self._continued:
      self._continued.afresh()
      self._continued.continuing = iteration >= self._continued_from
    self._actor.seed(seed + 1)
    self._actor.clear()
    self._budget.remaining = self._config.unroll_length
    episodes = []
    while self._budget.remaining > 0:
      result = self._loop.run_episode()
      if not self._budget.cut:  # Finished by a drop or the time limit.
        episodes.append(dict(self._env.summary(),
                             episode_return=float(result['episode_return'])))
    segment = {k: np.asarray(v) for k, v in self._actor.segment.items()}
    return dict(segment=segment, episodes=episodes, seconds=time.time() - start,
                node=ray.get_runtime_context().get_node_id() if ray.is_initialized() else None,
                resident_mb=run_logs.resident_mb())


  def step_rate(self, variables, steps):
    """Steps/s of this worker's environment under the policy's sampled actions, and nothing else.

    No Acme loop, metrics or PPO bookkeeping (log-probabilities, values,
    records): what collecting could reach on this worker's core, the
    benchmark's ceiling. Returns (steps/s, mean seconds per env.step).
    """
    self._variables.values = variables
    self._actor.update()
    self._bare.random_state.seed(0)
    timestep, stepping = self._bare.reset(), 0.0
    start = time.perf_counter()
    for _ in range(steps):
      action = self._actor.sample(timestep.observation)
      before = time.perf_counter()
      timestep = self._bare.step(action)
      stepping += time.perf_counter() - before
      if timestep.last():
        timestep = self._bare.reset()
    return steps / (time.perf_counter() - start), stepping / steps


RemoteWorker = ray.remote(num_cpus=1)(Worker)


def actor_variables(source):
  """A VariableSource's variables for the actors, as one dict to send them."""
  return dict(zip(acting.VARIABLE_NAMES, source.get_variables(acting.VARIABLE_NAMES)))


class Batches:
  """The learner's iterator: each iteration's segments from all the workers.

  With `policy_lag` 0 the workers collect with the learner's latest variables,
  then wait while it learns. With 1 they collect the next iteration while the
  learner learns from this one, with the variables it had before this update:
  collecting and learning overlap, and each batch is one update old when it is
  learned (PPO's ratio is still to the policy that chose the actions, as in
  APPO). `pending_variables` are then the variables of the batch under way,
  which a checkpoint keeps so that a resumed run collects what the
  uninterrupted one would have.

  A worker whose process dies is replaced by `make_worker(index)`, which
  collects the dead one's segment again: a segment depends only on the
  variables and the seeds, so the batch is the one the dead worker would have
  returned. `restarts` counts the replacements of the last batch.
  """

  def __init__(self, workers, variables, iteration, policy_lag, pending_variables=None,
               make_worker=None, max_restarts=3):
    self.workers = workers  # Ray actor handles; may be set after construction.
    self._variables = variables  # () -> the learner's variables, as the actors take them.
    self._iteration = iteration  # The iteration whose batch is collected next.
    self._lag = policy_lag
    self.pending_variables = pending_variables
    self._make_worker = make_worker
    self._max_restarts = max_restarts  # Of one worker in one iteration.
    self._pending = None
    self.episodes, self.collect_s, self.wait_s, self.restarts, self.nodes = [], 0.0, 0.0, 0, 0
    self.worker_mb = 0.0  # The largest resident memory of a worker, last batch.

  def _launch(self, variables):
    if self._lag:
      self.pending_variables = variables
    shared = ray.put(variables)
    self._pending = (shared, self._iteration,
                     [w.collect.remote(shared, self._iteration) for w in self.workers])
    self._iteration += 1

  def _gather(self):
    """The pending segments, in worker order; a dead worker is replaced."""
    shared, iteration, futures = self._pending
    results = []
    for index, future in enumerate(futures):
      for attempt in range(self._max_restarts + 1):
        try:
          results.append(ray.get(future))
          break
        except ray.exceptions.RayActorError as e:
          if self._make_worker is None or attempt == self._max_restarts:
            raise
          logging.warning('Worker %d died in iteration %d (%s); starting a replacement.',
                          index, iteration, type(e).__name__)
          self.restarts += 1
          self.workers[index] = self._make_worker(index)
          future = self.workers[index].collect.remote(shared, iteration)
    return results

  def __iter__(self):
    return self

  def __next__(self):
    self.restarts = 0  # Of this iteration's workers.
    if self._pending is None:  # The first batch, or every batch without lag.
      resumed = self._lag and self.pending_variables is not None
      self._launch(self.pending_variables if resumed else self._variables())
    start = time.time()
    results = self._gather()
    self.wait_s = time.time() - start
    self._pending = None
    if self._lag:
      self._launch(self._variables())  # Collected while the learner learns from `results`.
    self.episodes = [e for r in results for e in r['episodes']]
    self.nodes = len({r['node'] for r in results})  # The Ray nodes that collected it.
    self.worker_mb = max(r['resident_mb'] for r in results)
    self.collect_s = max(r['seconds'] for r in results)
    return {k: np.stack([r['segment'][k] for r in results]) for k in results[0]['segment']}
