"""A pass-through `dm_env` wrapper, the shape of Acme's (whose module does not
import with current JAX): subclasses override only what they change."""

import dm_env


class EnvironmentWrapper(dm_env.Environment):
  """Forwards everything to the wrapped environment, attributes included."""

  def __init__(self, environment):
    self._environment = environment

  def reset(self):
    return self._environment.reset()

  def step(self, action):
    return self._environment.step(action)

  def observation_spec(self):
    return self._environment.observation_spec()

  def action_spec(self):
    return self._environment.action_spec()

  def reward_spec(self):
    return self._environment.reward_spec()

  def discount_spec(self):
    return self._environment.discount_spec()

  def close(self):
    self._environment.close()

  def __getattr__(self, name):
    if name.startswith('__'):
      raise AttributeError(name)
    return getattr(self._environment, name)
