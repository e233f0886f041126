"""One task over many shapes: each episode a shape drawn from the task's seed.

A `dm_env.Environment` over one environment per shape, all of one hand and
one observation spec, that share a single `RandomState`: the draw of the
episode's shape, and every random choice of its episode, flow from the same
seed, so reseeding the mixture's `random_state` reseeds them all. Between
resets the mixture is the environment of the episode's shape: its `task`,
`physics` and the rest. The object's own observables (with `log_observables`),
named by its shape, are `object/...` here, the same for every shape.
"""

import numpy as np

from dmgait import wrappers


class ShapeMixture(wrappers.EnvironmentWrapper):
  """Episodes of a shape drawn uniformly from `environments` at each reset."""

  def __init__(self, environments, names, random_state):
    self._renames = [{key: 'object/' + key[len(name) + 1:] for key in env.observation_spec()
                      if key.startswith(name + '/')} for env, name in zip(environments, names)]
    specs = [self._renamed(env.observation_spec(), renames)
             for env, renames in zip(environments, self._renames)]
    if any(spec.keys() != specs[0].keys() for spec in specs):
      raise ValueError('Every shape of a mixture must have the same observations.')
    self._spec = specs[0]
    super().__init__(environments[0])  # Until the first reset draws one.
    self._environments, self.names = list(environments), tuple(names)
    self._index, self.shape = 0, self.names[0]
    self.random_state = random_state

  @staticmethod
  def _renamed(observation, renames):
    if not renames:
      return observation
    return type(observation)((renames.get(k, k), v) for k, v in observation.items())

  def _timestep(self, timestep):
    renames = self._renames[self._index]
    if not renames:  # Without log_observables: nothing to rename.
      return timestep
    return timestep._replace(observation=self._renamed(timestep.observation, renames))

  @property
  def random_state(self):
    """The `RandomState` of the shapes' draws and of every environment's episodes."""
    return self._state

  @random_state.setter
  def random_state(self, state):
    self._state = state
    for environment in self._environments:
      environment._random_state = state  # pylint: disable=protected-access

  # As composer's own attribute, for wrappers that set it (Shimmy's seeding).
  _random_state = random_state

  @property
  def env(self):
    """The environment of the episode's shape, as a wrapper's `env` is."""
    return self._environment

  def reset(self):
    self._index = self.random_state.randint(len(self._environments))
    self._environment, self.shape = self._environments[self._index], self.names[self._index]
    return self._timestep(self._environment.reset())

  def step(self, action):
    return self._timestep(self._environment.step(action))

  def observation_spec(self):
    return self._spec

  def close(self):
    for environment in self._environments:
      environment.close()


def random_state_of(seed):
  """The `RandomState` a mixture and its environments share, from a seed or a state."""
  return seed if isinstance(seed, np.random.RandomState) else np.random.RandomState(seed)
