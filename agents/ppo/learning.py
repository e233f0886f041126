"""The PPO learner: GAE, the clipped surrogate, Adam, running normalisation.

An Acme `core.Learner` and `VariableSource`: `step()` takes the next batch of
segments from its iterator and runs `num_epochs` passes of minibatch updates;
`get_variables` hands actors the parameters and the normalisation statistics
the batch was collected with.
"""

from typing import Iterator, NamedTuple

from acme import core
import jax
import jax.numpy as jnp
import numpy as np
import optax
import rlax

from agents.ppo import minibatches
from agents.ppo import normalization


class TrainingState(NamedTuple):
  params: dict
  opt_state: tuple
  key: jax.Array


def cache_compilations(directory):
  """Keeps XLA's compiled programs in `directory`: later runs skip compiling (seconds)."""
  jax.config.update('jax_compilation_cache_dir', str(directory))
  jax.config.update('jax_persistent_cache_min_compile_time_secs', 0.0)
  jax.config.update('jax_persistent_cache_min_entry_size_bytes', 0)


def advantages_and_returns(rewards, ends, values, discount, gae_lambda):
  """GAE over [workers, time] segments whose every episode end is a cut.

  Rewards at an end that was cut short already hold the bootstrap value
  (`acting.PPOActor.observe`), so every end has discount 0 here.
  """
  discounts = discount * (1.0 - ends)
  bootstrapped = jnp.concatenate([values, jnp.zeros_like(values[:, :1])], axis=1)
  gae = jax.vmap(rlax.truncated_generalized_advantage_estimation,
                 in_axes=(0, 0, None, 0))
  advantages = gae(rewards, discounts, gae_lambda, bootstrapped)
  return advantages, advantages + values


class PPOLearner(core.Learner):
  """Proximal policy optimisation on batches of fixed-length segments."""

  def __init__(self, networks, config, observation_size, seed,
               iterator: Iterator[dict], logger=None, policy_input_size=None):
    self._networks = networks
    self._config = config
    self._iterator = iterator
    self._logger = logger
    self._optimizer = optax.chain(
        optax.clip_by_global_norm(config.max_grad_norm),
        optax.adam(config.learning_rate))
    key, init_key = jax.random.split(jax.random.PRNGKey(seed))
    params = networks.init(init_key, jnp.zeros(observation_size))
    self._state = TrainingState(params, self._optimizer.init(params), key)
    self._observation_statistics = normalization.RunningStatistics.zeros(
        observation_size)
    self._return_statistics = normalization.RunningStatistics.zeros(1)
    self._update = jax.jit(self._make_update())
    self._gae = jax.jit(lambda r, e, v: advantages_and_returns(
        r, e, v, config.discount, config.gae_lambda))
    self.last_metrics = {}

  def loss(self, params, batch):
    """The PPO loss of a minibatch, and its parts."""
    config = self._config
    policy, value = self._networks.apply(params, batch['observation'])
    log_prob = policy.log_prob(batch['action'])
    ratio = jnp.exp(log_prob - batch['log_prob'])
    advantages = batch['advantage']
    if config.normalize_advantages:
      advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
    policy_loss = rlax.clipped_surrogate_pg_loss(ratio, advantages, config.clip_epsilon)
    value_loss = 0.5 * jnp.mean((value - batch['target']) ** 2)
    entropy = jnp.mean(policy.entropy())
    total = (policy_loss - config.entropy_cost * entropy
             + config.value_cost * value_loss)
    log_ratio = log_prob - batch['log_prob']
    return total, dict(
        loss=total, policy_loss=policy_loss, value_loss=value_loss, entropy=entropy,
        approx_kl=jnp.mean(ratio - 1.0 - log_ratio),
        clip_fraction=jnp.mean(jnp.abs(ratio - 1.0) > config.clip_epsilon))

  def _make_update(self):
    config = self._config
    grad = jax.grad(self.loss, has_aux=True)

    def update(state, batch):

      def minibatch_step(carry, minibatch):
        params, opt_state = carry
        gradients, metrics = grad(params, minibatch)
        updates, opt_state = self._optimizer.update(gradients, opt_state, params)
        return (optax.apply_updates(params, updates), opt_state), metrics

      (params, opt_state), metrics, key = minibatches.epochs(
          minibatch_step, (state.params, state.opt_state), batch, state.key,
          config.num_epochs, config.num_minibatches)
      return TrainingState(params, opt_state, key), jax.tree.map(jnp.mean, metrics)

    return update

  def warm_up(self, num_segments, segment_length, action_size):
    """Compiles the update and GAE for batches of this shape, learning nothing.

    Run beside the first collection, so that the first iteration does not wait
    for XLA; the state and statistics are left as they were.
    """
    size = num_segments * segment_length
    zeros = lambda *shape: np.zeros(shape, np.float32)
    self._gae(*(np.zeros((num_segments, segment_length)),) * 3)
    batch = dict(observation=zeros(size, self._observation_statistics.mean.shape[0]),
                 action=zeros(size, action_size), log_prob=zeros(size),
                 advantage=zeros(size), target=zeros(size))
    jax.block_until_ready(self._update(self._state, batch))

  def step(self):
    """Learns from the next batch of segments: [workers, time, ...] arrays."""
    self.learn(next(self._iterator))

  def learn(self, segments):
    config = self._config
    observations = np.asarray(segments['observation'])
    normalized = self._observation_statistics.normalize(
        observations, config.observation_clip).astype(np.float32)
    values = np.asarray(segments['value'], np.float64)
    if config.normalize_values:  # The value head works in normalised returns.
      values = values * self._return_statistics.std + self._return_statistics.mean
    rewards = np.asarray(segments['reward'], np.float64)
    advantages, returns = self._gae(
        rewards, np.asarray(segments['end'], np.float64), values)
    returns = np.asarray(returns)
    self._return_statistics = self._return_statistics.update(returns.reshape(-1, 1))
    target = returns
    if config.normalize_values:
      target = (returns - self._return_statistics.mean) / self._return_statistics.std
    flat = lambda x: np.asarray(x).reshape((-1,) + np.shape(x)[2:])
    batch = dict(
        observation=flat(normalized),
        action=flat(segments['action']).astype(np.float32),
        log_prob=flat(segments['log_prob']).astype(np.float32),
        advantage=flat(advantages).astype(np.float32),
        target=flat(target).astype(np.float32))
    self._state, metrics = self._update(self._state, batch)
    self._observation_statistics = self._observation_statistics.update(
        observations.reshape(-1, observations.shape[-1]))
    self.last_metrics = {k: float(v) for k, v in metrics.items()}
    if self._logger:
      self._logger.write(self.last_metrics)

  def get_variables(self, names):
    variables = dict(
        params=jax.device_get(self._state.params),
        observation_statistics=self._observation_statistics,
        return_statistics=self._return_statistics if self._config.normalize_values
        else None)
    return [variables[name] for name in names]

  def save(self):
    """The learner's whole state, as numpy arrays: for checkpoints."""
    return dict(state=jax.device_get(self._state),
                observation_statistics=tuple(self._observation_statistics),
                return_statistics=tuple(self._return_statistics))

  def restore(self, saved):
    """Takes `save()`'s state back, its arrays into this learner's own structure."""
    leaves = jax.tree.leaves(saved['state'])
    self._state = jax.tree.unflatten(jax.tree.structure(self._state),
                                     [jnp.asarray(leaf) for leaf in leaves])
    self._observation_statistics = normalization.RunningStatistics(
        *saved['observation_statistics'])
    self._return_statistics = normalization.RunningStatistics(*saved['return_statistics'])

  def start_from(self, saved):
    """Takes another run's networks and normalisers as the start of this one.

    The policy's log std, the optimiser's state and the random key stay this
    learner's own: a trained policy's noise has shrunk to almost nothing, and
    a start that does not explore again only repeats what it knew.
    """
    params = jax.tree.map(jnp.asarray, saved['state'][0])
    params = dict(params, **{'~': dict(params['~'], log_std=self._state.params['~']['log_std'])})
    self._state = TrainingState(params, self._optimizer.init(params), self._state.key)
    self._observation_statistics = normalization.RunningStatistics(
        *saved['observation_statistics'])
    self._return_statistics = normalization.RunningStatistics(*saved['return_statistics'])
