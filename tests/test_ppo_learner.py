"""The PPO learner's parts against plain references."""

import jax
import numpy as np
import pytest
import rlax

from agents.ppo import config as config_module
from agents.ppo import learning
from agents.ppo import networks
from agents.ppo import normalization
from dmgait.policies import numpy_networks


def numpy_gae(rewards, ends, values, discount, lam):
  """GAE written out step by step, the textbook way."""
  advantages = np.zeros_like(rewards)
  running = 0.0
  for t in reversed(range(len(rewards))):
    next_value = 0.0 if ends[t] or t + 1 == len(rewards) else values[t + 1]
    delta = rewards[t] + discount * next_value - values[t]
    running = delta + (0.0 if ends[t] else discount * lam * running)
    advantages[t] = running
  return advantages


def test_gae_matches_the_numpy_reference():
  rng = np.random.RandomState(0)
  rewards = rng.normal(size=(3, 50))
  values = rng.normal(size=(3, 50))
  ends = rng.uniform(size=(3, 50)) < 0.1
  ends[:, -1] = True  # Every segment ends with a cut.
  advantages, returns = learning.advantages_and_returns(
      rewards, ends.astype(float), values, 0.99, 0.95)
  for w in range(3):
    expected = numpy_gae(rewards[w], ends[w], values[w], 0.99, 0.95)
    np.testing.assert_allclose(advantages[w], expected, rtol=1e-5, atol=1e-5)
  np.testing.assert_allclose(returns, np.asarray(advantages) + values, rtol=1e-5)


@pytest.mark.parametrize('ratio,advantage,expected', [
    (1.0, 2.0, -2.0),    # On-policy: the plain policy gradient loss.
    (1.5, 2.0, -2.4),    # Above 1 + eps with a positive advantage: clipped.
    (0.5, 2.0, -1.0),    # Below 1 - eps with a positive advantage: not clipped.
    (0.5, -2.0, 1.6),    # Below 1 - eps with a negative advantage: clipped.
    (1.5, -2.0, 3.0),    # Above 1 + eps with a negative advantage: not clipped.
])
def test_clipped_surrogate_at_known_ratios(ratio, advantage, expected):
  loss = rlax.clipped_surrogate_pg_loss(
      np.array([ratio]), np.array([advantage]), 0.2)
  assert float(loss) == pytest.approx(expected, rel=1e-6)


def test_running_statistics_match_the_whole_data():
  rng = np.random.RandomState(1)
  data = rng.normal(3.0, 2.0, size=(1000, 4))
  stats = normalization.RunningStatistics.zeros(4)
  for chunk in np.array_split(data, 7):
    stats = stats.update(chunk)
  assert stats.count == 1000
  np.testing.assert_allclose(stats.mean, data.mean(axis=0), rtol=1e-10)
  np.testing.assert_allclose(stats.std, data.std(axis=0), rtol=1e-6)
  normalized = stats.normalize(data, clip=100.0)
  np.testing.assert_allclose(normalized.mean(axis=0), 0.0, atol=1e-9)
  np.testing.assert_allclose(normalized.std(axis=0), 1.0, rtol=1e-5)
  np.testing.assert_array_equal(
      normalization.RunningStatistics.zeros(4).std, 1.0)  # Nothing seen yet.


def _batch(rng, workers=2, steps=64, observation_size=6, action_size=3):
  return dict(
      observation=rng.normal(size=(workers, steps, observation_size)),
      action=rng.normal(size=(workers, steps, action_size)).astype(np.float32),
      log_prob=np.full((workers, steps), -3.0, np.float32),
      value=rng.normal(size=(workers, steps)),
      reward=rng.normal(size=(workers, steps)),
      end=np.tile(np.arange(steps) % 16 == 15, (workers, 1)))


def test_one_update_lowers_the_loss_on_a_fixed_batch():
  config = config_module.PPOConfig(num_minibatches=1, num_epochs=1, hidden_sizes=(32, 32))
  nets = networks.make_networks(3, config.hidden_sizes, config.initial_log_std)
  learner = learning.PPOLearner(nets, config, 6, seed=0, iterator=None)
  rng = np.random.RandomState(2)
  segments = _batch(rng)
  # Behaviour log-probs of the current policy, so the first ratio is 1.
  params = learner.get_variables(['params'])[0]
  policy, _ = nets.apply(params, segments['observation'])
  segments['log_prob'] = np.asarray(policy.log_prob(segments['action']))

  advantages, targets = learning.advantages_and_returns(
      segments['reward'], segments['end'].astype(float), segments['value'],
      config.discount, config.gae_lambda)
  batch = dict(observation=segments['observation'].reshape(-1, 6),
               action=segments['action'].reshape(-1, 3),
               log_prob=segments['log_prob'].reshape(-1),
               advantage=np.asarray(advantages).reshape(-1),
               target=np.asarray(targets).reshape(-1))
  # The learner's normaliser is the identity before its first update, so the
  # batch above is what that update optimises.
  before = float(learner.loss(params, batch)[0])
  learner.learn(segments)
  after = float(learner.loss(learner.get_variables(['params'])[0], batch)[0])
  assert after < before


def test_numpy_policy_matches_the_haiku_networks():
  nets = networks.make_networks(15, (64, 64), -1.0)
  params = nets.init(jax.random.PRNGKey(3), np.zeros(20))
  params = jax.tree.map(lambda p: p + 0.1 * np.random.RandomState(4).normal(size=p.shape),
                        params)  # Move the head away from its near-zero start.
  fast = numpy_networks.NumpyPolicy(params)
  for seed in range(3):
    observation = np.random.RandomState(seed).normal(size=20)
    policy, value = nets.apply(params, observation)
    np.testing.assert_allclose(fast.mean(observation), policy.loc, rtol=1e-4, atol=1e-5)
    assert fast.value(observation) == pytest.approx(float(value), rel=1e-4, abs=1e-5)
    action = np.asarray(policy.loc) + 0.3
    assert fast.log_prob(action, fast.mean(observation)) == pytest.approx(
        float(policy.log_prob(action)), rel=1e-4)


def test_a_privileged_value_sees_what_the_policy_does_not():
  nets = networks.make_networks(15, (32, 32), -1.0, policy_input_size=20)
  params = nets.init(jax.random.PRNGKey(3), np.zeros(28))
  params = jax.tree.map(lambda p: p + 0.1 * np.random.RandomState(4).normal(size=p.shape),
                        params)
  fast = numpy_networks.NumpyPolicy(params)
  assert fast.input_size == 20
  observation = np.random.RandomState(0).normal(size=28)
  changed = observation.copy()
  changed[20:] += 1.0  # Only the privileged entries.
  (policy, value), (policy_changed, value_changed) = (
      nets.apply(params, observation), nets.apply(params, changed))
  np.testing.assert_array_equal(policy.loc, policy_changed.loc)
  assert float(value) != pytest.approx(float(value_changed), abs=1e-4)
  np.testing.assert_allclose(fast.mean(observation), policy.loc, rtol=1e-4, atol=1e-5)
  assert fast.value(changed) == pytest.approx(float(value_changed), rel=1e-4, abs=1e-5)


def test_value_normalisation_learns_standardised_returns():
  config = config_module.PPOConfig(num_minibatches=1, num_epochs=2, hidden_sizes=(16,),
                                   normalize_values=True)
  nets = networks.make_networks(3, config.hidden_sizes, config.initial_log_std)
  learner = learning.PPOLearner(nets, config, 6, seed=0, iterator=iter([]))
  segments = _batch(np.random.RandomState(5))
  segments['reward'] = segments['reward'] * 100.0 + 50.0  # Large, offset returns.
  learner.learn(segments)
  (statistics,) = learner.get_variables(['return_statistics'])
  assert statistics.count == segments['reward'].size
  assert statistics.mean[0] > 100.0 and statistics.std[0] > 10.0
  assert np.isfinite(learner.last_metrics['value_loss'])
  assert learner.last_metrics['value_loss'] < 10.0  # Standardised targets.


def test_a_warm_up_compiles_and_learns_nothing():
  config = config_module.PPOConfig(num_minibatches=2, num_epochs=2, hidden_sizes=(16, 16))
  nets = networks.make_networks(3, config.hidden_sizes, config.initial_log_std)
  warmed, cold = (learning.PPOLearner(nets, config, 6, seed=0, iterator=None)
                  for _ in range(2))
  warmed.warm_up(2, 64, 3)
  segments = _batch(np.random.RandomState(4))
  for learner in (warmed, cold):
    learner.learn(segments)
  for a, b in zip(jax.tree.leaves(warmed.save()), jax.tree.leaves(cold.save())):
    np.testing.assert_array_equal(a, b)
