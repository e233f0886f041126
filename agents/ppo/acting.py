"""The PPO actor: samples actions and records what the learner needs.

An Acme `core.Actor`. Besides the action it records, per step, the raw
observation, the behaviour log-probability and the value estimate; at the end
of an episode cut short (time limit or step budget, discount 1) it folds the
discounted value of the last observation into the last reward, so that the
learner's GAE can treat every episode end alike.
"""

from acme import core
import numpy as np

from agents.ppo import normalization
from dmgait.policies import inputs
from dmgait.policies import numpy_networks

# What an actor takes from its variable source (the learner) at every update.
VARIABLE_NAMES = ('params', 'observation_statistics', 'return_statistics')


def as_variables(values):
  """Variables read back from a checkpoint, their statistics `RunningStatistics` again."""
  statistics = lambda s: None if s is None else normalization.RunningStatistics(*s)
  return dict(values, observation_statistics=statistics(values['observation_statistics']),
              return_statistics=statistics(values['return_statistics']))


class HeldVariables(core.VariableSource):
  """Variables held in a dict, for an actor away from the learner: a worker, a checkpoint."""

  def __init__(self, values=None):
    self.values = values or {}

  def get_variables(self, names):
    return [self.values[name] for name in names]


class PPOActor(core.Actor):
  """Samples from the Gaussian policy with seeded numpy noise."""

  def __init__(self, config, observation_keys, action_size, variable_source, seed,
               deterministic=False):
    self._config = config
    self._flatten = inputs.Flattener(observation_keys, config.finger_shared)
    self._action_size = action_size
    self._source = variable_source
    self._rng = np.random.RandomState(seed)
    self._deterministic = deterministic
    self._policy = None
    self._normalize = None  # The observation normaliser of the latest variables.
    self.clear()

  def seed(self, seed):
    self._rng = np.random.RandomState(seed)

  def clear(self):
    """Starts a new segment of recorded steps."""
    self.segment = {name: [] for name in
                    ('observation', 'action', 'log_prob', 'value', 'reward', 'end')}

  def _normalized(self, observation):
    return self._normalize(self._flatten(observation))

  def _noisy(self, mean):
    return (mean + self._policy.std * self._rng.standard_normal(self._action_size)
            ).astype(np.float32)

  def sample(self, observation):
    """An action from the policy, recording nothing."""
    return self._noisy(self._policy.mean(self._normalized(observation)))

  def select_action(self, observation):
    flat = self._flatten(observation)
    normalized = self._normalize(flat)
    mean = self._policy.mean(normalized)
    if self._deterministic:
      return mean
    action = self._noisy(mean)
    record = self.segment
    record['observation'].append(flat)
    record['action'].append(action)
    record['log_prob'].append(self._policy.log_prob(action, mean))
    record['value'].append(self._policy.value(normalized))
    return action

  def observe_first(self, timestep):
    del timestep  # The first observation is recorded by select_action.

  def observe(self, action, next_timestep):
    if self._deterministic:
      return
    reward = float(next_timestep.reward)
    ended = next_timestep.last()
    if ended and next_timestep.discount > 0:  # Cut short: bootstrap.
      value = self._policy.value(self._normalized(next_timestep.observation))
      if self._return_statistics is not None:  # The value head is normalised.
        value = value * float(self._return_statistics.std[0]) + float(
            self._return_statistics.mean[0])
      reward += self._config.discount * float(next_timestep.discount) * value
    self.segment['reward'].append(reward)
    self.segment['end'].append(ended)

  def update(self, wait=False):
    del wait  # Variables are always fetched synchronously.
    params, statistics, self._return_statistics = self._source.get_variables(
        VARIABLE_NAMES)
    self._policy = numpy_networks.NumpyPolicy(params, self._config.finger_shared,
                                            self._config.finger_index)
    if self._deterministic:  # Acting alone needs only the policy's inputs.
      statistics = statistics.head(self._policy.input_size)
    self._normalize = statistics.normalizer(self._config.observation_clip)
