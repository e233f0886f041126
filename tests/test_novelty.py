"""The novelty bonus (random network distillation) by its meaning."""

import dataclasses

import numpy as np
import pytest

from agents.ppo import config as config_module
from agents.ppo import novelty


def _novelty(size=6, seed=0):
  config = dataclasses.replace(config_module.PPOConfig(), novelty_cost=0.1,
                               novelty_hidden_sizes=(32, 32), learning_rate=1e-3,
                               num_minibatches=2)
  return novelty.Novelty(config, size, seed)


def test_what_the_hand_keeps_doing_stops_paying_and_what_it_has_not_done_pays():
  rng = np.random.RandomState(0)
  familiar = rng.normal(0.0, 0.3, size=(8, 256, 6)).astype(np.float32)  # A held grasp.
  model = _novelty()
  ends = np.zeros(familiar.shape[:2], bool)
  ends[:, -1] = True
  first = model.bonus(familiar, ends).mean()
  for _ in range(30):
    last = model.bonus(familiar, ends).mean()
  assert last < 0.5 * first  # The predictor has learned the familiar states.
  novel = familiar[0].copy()
  novel[:, 2] += 3.0  # A joint far from where it has ever been.
  assert np.median(model.errors(novel)) > 3.0 * np.median(model.errors(familiar[1]))


def test_each_step_earns_the_novelty_of_the_observation_it_leads_to():
  rng = np.random.RandomState(1)
  observations = rng.normal(size=(2, 10, 6)).astype(np.float32)
  ends = np.zeros((2, 10), bool)
  ends[:, -1] = True
  ends[0, 4] = True  # An episode ended at step 4; step 5 starts the next.
  model = _novelty()
  errors = model.errors(observations)  # Before the bonus trains the predictor.
  bonus = model.bonus(observations, ends)
  assert np.all(bonus[ends] == 0.0)
  paid = ~ends
  # Scaled by the errors' standard deviation over the batch.
  np.testing.assert_allclose(bonus[:, :-1][paid[:, :-1]] * errors.std(),
                             errors[:, 1:][paid[:, :-1]], rtol=1e-3)


def test_the_state_saved_is_the_state_restored():
  rng = np.random.RandomState(2)
  observations = rng.normal(size=(2, 64, 6)).astype(np.float32)
  ends = np.zeros((2, 64), bool)
  ends[:, -1] = True
  model = _novelty()
  model.bonus(observations, ends)
  copy = _novelty(seed=5)
  copy.restore(model.save())
  np.testing.assert_array_equal(model.bonus(observations, ends), copy.bonus(observations, ends))


@pytest.mark.parametrize('seed', [0, 1])
def test_the_target_is_never_trained(seed):
  model = _novelty(seed=seed)
  before = model.save()['state'].target
  observations = np.random.RandomState(seed).normal(size=(1, 32, 6)).astype(np.float32)
  model.bonus(observations, np.eye(1, 32, 31, dtype=bool))
  after = model.save()['state'].target
  for layer in before:
    for name in before[layer]:
      np.testing.assert_array_equal(before[layer][name], after[layer][name])
