"""The PPO actor: samples actions and records what the learner needs.

An Acme `core.Actor`. Besides the action it records, per step, the raw
observation, the behaviour log-probability and the value estimate; at the end
of an episode cut short (time limit or step budget, discount 1) it folds the
discounted value of the last observation into the last reward, so that the
learner's GAE can treat every episode end alike.
"""

from acme import core
import numpy as np

from agents.ppo import fingers
from agents.ppo import numpy_policy

# What an actor takes from its variable source (the learner) at every update.
VARIABLE_NAMES = ('params', 'observation_statistics', 'return_statistics')


class HeldVariables(core.VariableSource):
  """Variables held in a dict, for an actor away from the learner: a worker, a checkpoint."""

  def __init__(self, values=None):
    self.values = values or {}

  def get_variables(self, names):
    return [self.values[name] for name in names]


def flatten(observation, keys, finger_shared=False):
  """The networks' input: the named observations, flattened and concatenated.

  With `finger_shared` the hand's observations come finger by finger, each in
  its finger's frame (`agents/ppo/fingers.py`); privileged ones follow as they are.
  """
  if not finger_shared:
    return np.concatenate([np.ravel(observation[k]) for k in keys])
  hand = [k for k in keys if k.startswith('hand/')]
  return np.concatenate([fingers.finger_rows(observation, hand).ravel()] +
                        [np.ravel(observation[k]) for k in keys if k not in hand])


class Flattener:
  """`flatten` for one set of keys, at an actor's every step.

  Turning vectors into the fingers' frames and reordering them by finger is
  linear, so with `finger_shared` it is one product with a matrix made once
  from `flatten` itself: a few microseconds a step instead of a dozen.
  """

  def __init__(self, keys, finger_shared=False):
    self._keys, self._finger_shared = tuple(keys), finger_shared
    self._matrix = None

  def __call__(self, observation):
    raw = np.concatenate([np.ravel(observation[k]) for k in self._keys])
    if not self._finger_shared:
      return raw
    if self._matrix is None or self._matrix.shape[1] != raw.size:
      self._matrix = self._linear_map(observation, raw.size)
    return self._matrix @ raw

  def _linear_map(self, observation, size):
    shapes = [np.shape(observation[k]) for k in self._keys]
    ends = np.cumsum([int(np.prod(shape)) for shape in shapes])
    columns = []
    for unit in np.eye(size):
      parts = np.split(unit, ends[:-1])
      columns.append(flatten({k: part.reshape(shape) for k, part, shape in
                              zip(self._keys, parts, shapes)}, self._keys, True))
    return np.stack(columns, axis=1)


class PPOActor(core.Actor):
  """Samples from the Gaussian policy with seeded numpy noise."""

  def __init__(self, config, observation_keys, action_size, variable_source, seed,
               deterministic=False):
    self._config = config
    self._flatten = Flattener(observation_keys, config.finger_shared)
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

  def select_action(self, observation):
    flat = self._flatten(observation)
    normalized = self._normalize(flat)
    mean = self._policy.mean(normalized)
    if self._deterministic:
      return mean
    action = (mean + self._policy.std * self._rng.standard_normal(self._action_size)
              ).astype(np.float32)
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
    self._policy = numpy_policy.NumpyPolicy(params, self._config.finger_shared,
                                            self._config.finger_index)
    if self._deterministic:  # Acting alone needs only the policy's inputs.
      statistics = statistics.head(self._policy.input_size)
    self._normalize = statistics.normalizer(self._config.observation_clip)
