"""Colored exploration noise: its statistics, and the actor that samples it."""

import dataclasses

import jax
import numpy as np
import pytest

from agents.ppo import acting
from agents.ppo import config as config_module
from agents.ppo import networks
from agents.ppo import noise
from agents.ppo import normalization


def lag_correlation(x, lag):
  return float(np.mean(x[:, :-lag] * x[:, lag:]))


@pytest.mark.parametrize('exponent', [0.0, 0.5, 1.0, 2.0])
@pytest.mark.parametrize('length', [600, 601])
def test_every_sample_is_a_standard_normal(exponent, length):
  x = noise.colored_noise(exponent, 4000, length, np.random.RandomState(0))
  assert x.shape == (4000, length)
  assert abs(x.mean()) < 0.1
  for t in (0, length // 2, length - 1):  # Across sequences, at fixed times.
    assert x[:, t].var() == pytest.approx(1.0, abs=0.1), t
  assert x.var() == pytest.approx(1.0, abs=0.05)


def test_white_noise_is_uncorrelated_and_colored_noise_keeps_its_direction():
  rng = np.random.RandomState(1)
  white, half, pink = (noise.colored_noise(b, 2000, 600, rng) for b in (0.0, 0.5, 1.0))
  assert abs(lag_correlation(white, 1)) < 0.02
  assert lag_correlation(half, 1) > 0.2
  assert lag_correlation(pink, 1) > lag_correlation(half, 1) + 0.2
  assert lag_correlation(pink, 20) > 0.15
  # What exploration gains: how far 20 steps of noise carry a joint.
  travel = lambda x: x[:, :20].sum(axis=1).std()
  assert travel(white) == pytest.approx(np.sqrt(20), rel=0.1)
  assert travel(pink) > 2.5 * travel(white)


@pytest.mark.parametrize('exponent,length,message', [
    (-0.5, 600, 'exponent must be >= 0'), (1.0, 1, 'at least 2 samples')])
def test_bad_arguments_are_refused(exponent, length, message):
  with pytest.raises(ValueError, match=message):
    noise.colored_noise(exponent, 3, length, np.random.RandomState(0))


class _Source:

  def __init__(self, values):
    self._values = values

  def get_variables(self, names):
    return [self._values[name] for name in names]


def _actor(exponent, seed=0, action_size=4, observation_size=6):
  config = dataclasses.replace(config_module.PPOConfig(), noise_exponent=exponent,
                               hidden_sizes=(8,))
  params = networks.make_networks(action_size, config.hidden_sizes, config.initial_log_std).init(
      jax.random.PRNGKey(0), np.zeros(observation_size))
  source = _Source(dict(params=params,
                        observation_statistics=normalization.RunningStatistics.zeros(
                            observation_size),
                        return_statistics=None))
  actor = acting.PPOActor(config, ['o'], action_size, source, seed, noise_length=300)
  actor.update()
  return actor


def _episode_noise(actor, steps):
  """The actor's standardised noise over one episode at a fixed observation."""
  actor.observe_first(None)
  observation = {'o': np.linspace(-1.0, 1.0, 6)}
  mean = actor._policy.mean(actor._normalized(observation))  # pylint: disable=protected-access
  std = actor._policy.std  # pylint: disable=protected-access
  return np.stack([(actor.select_action(observation) - mean) / std
                   for _ in range(steps)], axis=1)


@pytest.mark.parametrize('exponent', [0.0, 1.0])
def test_the_actor_samples_noise_of_its_color_and_logs_its_probability(exponent):
  actor = _actor(exponent)
  # 700 steps: past one drawn sequence of 300, so a second and third are drawn.
  z = np.concatenate([_episode_noise(actor, 700) for _ in range(8)], axis=0)
  assert z.var() == pytest.approx(1.0, abs=0.15)
  if exponent == 0:
    assert abs(lag_correlation(z, 1)) < 0.05
  else:
    assert lag_correlation(z, 1) > 0.6
  # The recorded log-probability is the policy's diagonal Gaussian one.
  std = actor._policy.std  # pylint: disable=protected-access
  last = z[-4:, -1]  # The last episode's last step.
  expected = float(np.sum(-0.5 * last ** 2 - np.log(std) - 0.5 * np.log(2 * np.pi)))
  assert actor.segment['log_prob'][-1] == pytest.approx(expected, rel=1e-4)
  assert len(actor.segment['log_prob']) == 8 * 700


def test_colored_noise_is_seeded_and_fresh_each_episode():
  first, second = _actor(1.0, seed=3), _actor(1.0, seed=3)
  np.testing.assert_array_equal(_episode_noise(first, 50), _episode_noise(second, 50))
  assert not np.allclose(_episode_noise(first, 50), _episode_noise(first, 50))
