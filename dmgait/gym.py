"""The suite's tasks as Gymnasium environments, through Farama's Shimmy.

    from dmgait import gym
    env = gym.make('gait_cube_z', task_kwargs={'random': 0})

or, once this module is imported, `gymnasium.make('dmgait/gait_cube_z-v0')`.
Observations are Gymnasium's `Dict` of the task's observations, actions a
`Box` in [-1, 1]. Needs the `gym` extra: `pip install 'dmgait[gym]'`.
"""

import gymnasium
from shimmy import dm_control_compatibility

from dmgait import suite


def make(task_name, task_kwargs=None, environment_kwargs=None, render_mode=None):
  """A Gymnasium environment of the `hand` task `task_name`, `suite.load`'s arguments beside."""
  return dm_control_compatibility.DmControlCompatibilityV0(
      suite.load('hand', task_name, task_kwargs=task_kwargs,
                 environment_kwargs=environment_kwargs),
      render_mode=render_mode)


for _, _task_name in suite.ALL_TASKS:
  gymnasium.register(id=f'dmgait/{_task_name}-v0', entry_point=make,
                     kwargs=dict(task_name=_task_name))
