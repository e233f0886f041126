"""A warm start outside the paper: the policy imitates the scripted gait before PPO.

It tells apart two reasons PPO may not finger-gait from Stable Grasp Sampling:
never finding a gait, or not keeping one it has. The scripted gait
(`dmgait.scripted_gait`) is privileged and runs from the fixed grasp; the
policy learns its actions from its own observations only, on episodes whose
actions carry Gaussian noise so that it also sees how to recover (DART).
"""

import numpy as np

from agents.ppo import acting
from agents.ppo import collection
from dmgait import initializers
from dmgait import scripted_gait
from dmgait import suite


def scripted_gait_demonstrations(task, task_kwargs, config, episodes, action_noise, seed):
  """Returns (observations, actions): the learner's inputs and the gait's clean actions.

  `task_kwargs` are the fixed grasp's task options.
  """
  env = suite.load('hand', task, task_kwargs=dict(task_kwargs, random=seed))
  if env.task.object.shape not in initializers.ROUND_SHAPES:
    raise ValueError(f'the scripted gait turns the {", ".join(initializers.ROUND_SHAPES)} '
                     f'only, not the {env.task.object.shape}')
  keys = collection.observation_keys(env) + collection.privileged_keys(env, config)
  observations, actions = [], []
  for timestep, action in scripted_gait.noisy_episodes(
      env, episodes, action_noise, np.random.RandomState(seed)):
    observations.append(acting.flatten(timestep.observation, keys))
    actions.append(action)
  env.close()
  return np.array(observations), np.array(actions)
