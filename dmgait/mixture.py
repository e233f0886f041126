"""One task over many shapes: each episode a shape drawn from the task's seed.

A `dm_env.Environment` over one environment per shape, all of one hand and
one observation spec, that share a single `RandomState`: the draw of the
episode's shape, and every random choice of its episode, flow from the same
seed, so reseeding the mixture's `random_state` reseeds them all. Between
resets the mixture is the environment of the episode's shape: its `task`,
`physics` and the rest.
"""

import numpy as np

from dmgait import wrappers


class ShapeMixture(wrappers.EnvironmentWrapper):
  """Episodes of a shape drawn uniformly from `environments` at each reset."""

  def __init__(self, environments, names, random_state):
    specs = [env.observation_spec() for env in environments]
    if any(spec != specs[0] for spec in specs):
      raise ValueError('Every shape of a mixture must have the same observations.')
    super().__init__(environments[0])  # Until the first reset draws one.
    self._environments, self.names = list(environments), tuple(names)
    self.shape = self.names[0]
    self.random_state = random_state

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
    index = self.random_state.randint(len(self._environments))
    self._environment, self.shape = self._environments[index], self.names[index]
    return self._environment.reset()

  def close(self):
    for environment in self._environments:
      environment.close()


def random_state_of(seed):
  """The `RandomState` a mixture and its environments share, from a seed or a state."""
  return seed if isinstance(seed, np.random.RandomState) else np.random.RandomState(seed)
