"""The workers' batches: what each iteration collects, with and without policy lag, on Ray."""

import dataclasses

import jax
import numpy as np
import pytest
import ray

from agents.ppo import cluster
from agents.ppo import collection
from agents.ppo import config as config_module
from agents.ppo import networks
from agents.ppo import normalization
from dmgait import suite
from tests import test_faults

TASK, TASK_KWARGS = 'gait_sphere_z', dict(init='fixed', drop_penalty=50.0)
CONFIG = config_module.PPOConfig(unroll_length=64, hidden_sizes=(16, 16))
OBSERVATION_SIZE = 65  # The hand's observables of the z-axis tasks.


@pytest.fixture(scope='module')
def workers():
  cluster.start(None, 2)
  yield [collection.RemoteWorker.remote(TASK, TASK_KWARGS, CONFIG, 0, i) for i in range(2)]
  ray.shutdown()


def _variables(seed):
  """Distinct policies: each gives its own actions and log-probabilities."""
  nets = networks.make_networks(15, CONFIG.hidden_sizes, CONFIG.initial_log_std)
  params = nets.init(jax.random.PRNGKey(seed), np.zeros(OBSERVATION_SIZE, np.float32))
  params = jax.tree.map(lambda p: np.asarray(p) + 0.3 * np.random.RandomState(seed).normal(
      size=p.shape), params)
  return dict(params=params, return_statistics=None,
              observation_statistics=normalization.RunningStatistics.zeros(OBSERVATION_SIZE))


class _Learner:
  """The variables a learner would hand out: new ones after each update."""

  def __init__(self, variables):
    self._variables = iter(variables)
    self.update()

  def update(self):
    self.current = next(self._variables)


def _collect(workers, policy_lag, variables, iterations=3):
  """The batches of `iterations` iterations, each followed by an update."""
  learner = _Learner(variables)
  batches = collection.Batches(workers, lambda: learner.current, 0, policy_lag)
  collected = []
  for _ in range(iterations):
    collected.append(next(batches))
    learner.update()
  return collected


def test_a_lagged_batch_is_collected_with_the_variables_from_before_the_last_update(workers):
  a, b, c, d = (_variables(seed) for seed in range(4))
  lagged = _collect(workers, 1, [a, b, c, d])
  assert [batch['log_prob'].shape for batch in lagged] == [(2, 64)] * 3
  # Lagged, the batches hold what the learner's variables of one update before
  # (a, then a, then b) collect without lag.
  for lag_batch, batch in zip(lagged, _collect(workers, 0, [a, a, b, c])):
    for key in ('observation', 'action', 'log_prob', 'reward'):
      np.testing.assert_array_equal(lag_batch[key], batch[key])
  # Without lag the second batch would already take the updated variables.
  latest = _collect(workers, 0, [a, b, c, d])
  np.testing.assert_array_equal(latest[0]['action'], lagged[0]['action'])
  assert not np.allclose(latest[1]['log_prob'], lagged[1]['log_prob'])


def test_a_resumed_lagged_collection_starts_from_the_pending_variables(workers):
  first, second = _variables(0), _variables(1)
  whole = collection.Batches(workers, iter([first, first, second]).__next__, 0, 1)
  next(whole)
  pending = whole.pending_variables  # What a checkpoint after one iteration keeps.
  expected = next(whole)
  # The resumed learner has updated once: it holds `second`, the batch under way `first`.
  resumed = collection.Batches(workers, iter([second, second]).__next__, 1, 1, pending)
  np.testing.assert_array_equal(next(resumed)['log_prob'], expected['log_prob'])


def test_policy_lags_other_than_0_and_1_are_refused():
  with pytest.raises(ValueError, match='policy_lag must be 0 .* or 1 .* got 2'):
    config_module.PPOConfig(policy_lag=2)


def test_training_episodes_are_cut_at_their_length_and_bootstrapped():
  config = config_module.PPOConfig(unroll_length=100, hidden_sizes=(16, 16),
                                   training_episode_seconds=1.0)
  worker = collection.Worker('gait_sphere_z', dict(init='fixed'), config, seed=0, index=0)
  variables = test_faults._variables(config)
  result = worker.collect(variables, iteration=0)
  episodes = result['episodes']
  # 1 s of 50 ms steps: episodes of 20 steps, unless a drop ends one sooner.
  assert len(episodes) >= 4
  assert all(e['steps'] == 20 or e['dropped'] for e in episodes)
  assert any(not e['dropped'] for e in episodes)
  ends = np.flatnonzero(result['segment']['end'])
  assert len(ends) >= 5 and ends[0] <= 19
  # A cut is bootstrapped: its last reward holds the discounted value of what follows.
  full = collection.Worker('gait_sphere_z', dict(init='fixed'), dataclasses.replace(
      config, training_episode_seconds=0.0), seed=0, index=0).collect(variables, iteration=0)
  assert not full['episodes']  # 100 steps of the task's own 30 s episode: none finished.
  cut = ends[0]
  assert result['segment']['reward'][cut] != full['segment']['reward'][cut]
  np.testing.assert_allclose(result['segment']['reward'][:cut], full['segment']['reward'][:cut])
  with pytest.raises(ValueError, match='training_episode_seconds must be > 0'):
    config_module.PPOConfig(training_episode_seconds=-1.0)


def test_continued_episodes_go_on_from_where_the_last_was_cut():
  environment = suite.load('hand', 'gait_sphere_z', task_kwargs=dict(init='fixed', random=0))
  # Episodes of 1 s, runs of them of 3 s.
  continued = collection.ContinuedEpisodes(environment, episode_steps=20, chain_steps=60)
  random_state = np.random.RandomState(0)
  step = lambda: continued.step(random_state.uniform(-0.3, 0.3, 15))
  for continuing in (False, True):
    continued.continuing = continuing
    timestep = continued.reset()
    for start in (1.0, 2.0, 3.0):
      for _ in range(19):
        assert step().mid()
      cut = step()
      assert cut.last() and cut.discount == 1.0  # A cut: bootstrapped.
      assert environment.physics.time() == pytest.approx(start if continuing else 1.0)
      timestep = continued.reset()
      if continuing and start < 3.0:  # Goes on: the same grasp, the same time.
        assert environment.physics.time() == pytest.approx(start)
        for key, value in cut.observation.items():
          np.testing.assert_array_equal(timestep.observation[key], value)
      else:  # Afresh; or after 3 s of one grasp, whose run of episodes ends there.
        assert environment.physics.time() == 0.0
  step()
  continued.afresh()  # What a worker does at the start of an iteration.
  continued.reset()
  assert environment.physics.time() == 0.0


def test_continued_episodes_start_once_their_steps_are_trained_and_keep_iterations_reproducible():
  config = config_module.PPOConfig(unroll_length=150, hidden_sizes=(16, 16),
                                   training_episode_seconds=1.0, continued_seconds=3.0,
                                   continued_from_steps=151)  # From the third iteration.
  worker = collection.Worker('gait_sphere_z', dict(init='fixed'), config, seed=0, index=0)
  variables = test_faults._variables(config)
  segments = [worker.collect(variables, iteration)['segment']['observation']
              for iteration in (1, 2, 1)]
  fixed_grasp = segments[0][0]
  # Episodes of 20 steps; before continuing, each starts from the fixed grasp ...
  for start in (20, 40, 60):
    np.testing.assert_array_equal(segments[0][start], fixed_grasp)
  # ... and once continuing, only the first of every three (3 s of one grasp).
  np.testing.assert_array_equal(segments[1][0], fixed_grasp)
  np.testing.assert_array_equal(segments[1][60], fixed_grasp)
  assert not np.allclose(segments[1][20], fixed_grasp)
  assert not np.allclose(segments[1][40], fixed_grasp)
  # An iteration's data depends only on the variables and the seeds.
  np.testing.assert_array_equal(segments[2], segments[0])
  with pytest.raises(ValueError, match='continued_seconds must be 0, or longer than'):
    config_module.PPOConfig(training_episode_seconds=5.0, continued_seconds=5.0)


def test_the_benchmarks_ceiling_steps_the_workers_environment_and_leaves_its_batches_alone():
  config = config_module.PPOConfig(unroll_length=64, hidden_sizes=(16, 16))
  variables = test_faults._variables(config)
  measured = collection.Worker(TASK, TASK_KWARGS, config, seed=0, index=0)
  rate, step_seconds = measured.step_rate(variables, 100)
  assert rate > 0 and 0 < step_seconds < 1 / rate  # env.step is part of each step's time.
  assert all(not v for v in measured._actor.segment.values())  # It records nothing.
  fresh = collection.Worker(TASK, TASK_KWARGS, config, seed=0, index=0)
  ours, theirs = measured.collect(variables, 1), fresh.collect(variables, 1)
  for key in theirs['segment']:
    np.testing.assert_array_equal(ours['segment'][key], theirs['segment'][key])
