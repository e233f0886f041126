"""Random network distillation: a novelty bonus for PPO's exploration.

Burda, Edwards, Storkey and Klimov, "Exploration by Random Network
Distillation" (2018, arXiv 1810.12894). A fixed, randomly initialised MLP (the
target) embeds the policy's observations; a second MLP (the predictor) is
trained to match it on the states the policy visits. Its error stays large
where the hand has seldom been (a fingertip lifted off the object, a roll joint
moved back along it while the others hold) and shrinks as those states recur.
Paid as a bonus, it rewards trying the hand configurations a regrasp passes
through, which the twist-then-hold policy never reaches by Gaussian noise. It
reads only what the policy reads: the hand's joints and touch.
"""

from typing import NamedTuple

import haiku as hk
import jax
import jax.numpy as jnp
import numpy as np
import optax

from agents.ppo import minibatches
from agents.ppo import normalization


class NoveltyState(NamedTuple):
  target: dict  # Never trained.
  predictor: dict
  opt_state: tuple
  key: jax.Array


def _mlp(hidden_sizes, embedding_size, name):
  return hk.nets.MLP(list(hidden_sizes) + [embedding_size], activation=jax.nn.elu,
                     name=name)


class Novelty:
  """The predictor's error on each step's next observation, as a bonus.

  Observations come normalised by PPO's running statistics (and clipped as the
  policy sees them). Errors are divided by their running standard deviation, so
  `PPOConfig.novelty_cost` weighs a bonus of unit scale against the task's
  reward whatever the observations' units.
  """

  def __init__(self, config, input_size, seed):
    self._config = config
    sizes, embedding = config.novelty_hidden_sizes, config.novelty_embedding_size
    self._target = hk.without_apply_rng(hk.transform(
        lambda x: _mlp(sizes, embedding, 'novelty_target')(x)))
    self._predictor = hk.without_apply_rng(hk.transform(
        lambda x: _mlp(sizes, embedding, 'novelty_predictor')(x)))
    self._optimizer = optax.adam(config.learning_rate)
    key, target_key, predictor_key = jax.random.split(jax.random.PRNGKey(seed + 1), 3)
    dummy = jnp.zeros(input_size)
    predictor = self._predictor.init(predictor_key, dummy)
    self._state = NoveltyState(self._target.init(target_key, dummy), predictor,
                               self._optimizer.init(predictor), key)
    self._error_statistics = normalization.RunningStatistics.zeros(1)
    self._errors = jax.jit(self._squared_errors)
    self._update = jax.jit(self._make_update())

  def _squared_errors(self, target, predictor, observations):
    embedding = self._target.apply(target, observations)
    return jnp.mean((self._predictor.apply(predictor, observations)
                     - jax.lax.stop_gradient(embedding)) ** 2, axis=-1)

  def _make_update(self):
    config = self._config

    def loss(predictor, target, observations):
      return jnp.mean(self._squared_errors(target, predictor, observations))

    grad = jax.value_and_grad(loss)

    def update(state, observations):

      def minibatch_step(carry, minibatch):
        predictor, opt_state = carry
        value, gradients = grad(predictor, state.target, minibatch)
        updates, opt_state = self._optimizer.update(gradients, opt_state, predictor)
        return (optax.apply_updates(predictor, updates), opt_state), value

      (predictor, opt_state), losses, key = minibatches.epochs(
          minibatch_step, (state.predictor, state.opt_state), observations, state.key,
          config.num_epochs, config.num_minibatches)
      return NoveltyState(state.target, predictor, opt_state, key), jnp.mean(losses)

    return update

  def errors(self, observations):
    """The predictor's squared error on each observation, unscaled; trains nothing."""
    return np.asarray(self._errors(self._state.target, self._state.predictor,
                                   jnp.asarray(observations)), np.float64)

  def bonus(self, observations, ends):
    """Each step's bonus: the novelty of the observation it leads to.

    Args:
      observations: [workers, time, size] normalised policy observations.
      ends: [workers, time], true where an episode ended (or the segment was
        cut) at that step; its next observation is not in the segment, and the
        step earns no bonus.

    Returns:
      [workers, time] bonuses, and trains the predictor on the observations.
    """
    errors = self.errors(observations)
    self._error_statistics = self._error_statistics.update(errors.reshape(-1, 1))
    following = np.concatenate([errors[:, 1:], np.zeros_like(errors[:, :1])], axis=1)
    bonus = np.where(np.asarray(ends, bool), 0.0,
                     following / float(self._error_statistics.std[0]))
    flat = np.asarray(observations, np.float32).reshape(-1, observations.shape[-1])
    self._state, self.last_loss = self._update(self._state, jnp.asarray(flat))
    return bonus

  def save(self):
    return dict(state=jax.device_get(self._state),
                error_statistics=tuple(self._error_statistics))

  def restore(self, saved):
    self._state = NoveltyState(*jax.tree.map(jnp.asarray, tuple(saved['state'])))
    self._error_statistics = normalization.RunningStatistics(*saved['error_statistics'])
