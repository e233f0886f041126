"""A warm start outside the paper: the policy imitates the scripted gait before PPO.

It tells apart two reasons PPO may not finger-gait from Stable Grasp Sampling:
never finding a gait, or not keeping one it has. The scripted gait
(`dmgait.scripted_gait`) is privileged; the policy learns its actions from its
own observations only, on episodes whose actions carry Gaussian noise so that
it also sees how to recover (DART). Episodes from the fixed grasp show the gait;
episodes from SGS grasps, played with the gait that follows the object
(`SGS_RECENTRE`), also show how to take hold of a grasp of three or four
fingertips first. Of those, only episodes the gait holds to the end are kept.
"""

import numpy as np

from agents.ppo import acting
from agents.ppo import collection
from dmgait import initializers
from dmgait import scripted_gait
from dmgait import suite

# How far the gait draws an off-centre object back to the grasp centre each
# step from SGS grasps. Measured without noise, of 10 SGS starts (seed 1000):
# 0.5 held 9, 0.35 and 0.65 held 7, 0.8 held 3, 0.2 and the open-loop gait (0)
# none; of 20 (seed 2000): 0.5 held 10, 0.6 held 14, the open-loop gait none.
SGS_RECENTRE = 0.5
# Episodes tried per episode kept from SGS grasps, at most.
_MAX_TRIES = 5


def scripted_gait_demonstrations(task, task_kwargs, config, episodes, action_noise, seed):
  """Returns (observations, actions): the learner's inputs and the gait's clean actions.

  `task_kwargs` are the options of the task the episodes start from: the fixed
  grasp, or SGS (then only held episodes count towards `episodes`).
  """
  env = suite.load('hand', task, task_kwargs=dict(task_kwargs, random=seed))
  if env.task.object.shape not in initializers.ROUND_SHAPES:
    raise ValueError(f'the scripted gait turns the {", ".join(initializers.ROUND_SHAPES)} '
                     f'only, not the {env.task.object.shape}')
  from_sgs = task_kwargs['init'] == 'sgs'
  keys = collection.observation_keys(env) + collection.privileged_keys(env, config)
  rng = np.random.RandomState(seed)
  observations, actions, kept = [], [], 0
  for tries in range(1, (_MAX_TRIES if from_sgs else 1) * episodes + 1):
    episode = [(acting.flatten(timestep.observation, keys, config.finger_shared), action)
               for timestep, action in scripted_gait.noisy_episodes(
                   env, 1, action_noise, rng,
                   recentre=SGS_RECENTRE if from_sgs else 0.0)]
    if from_sgs and env.task.grasp_state.dropped:
      continue
    observations += [o for o, _ in episode]
    actions += [a for _, a in episode]
    kept += 1
    if kept == episodes:
      break
  env.close()
  if kept < episodes:
    raise ValueError(f'the scripted gait held only {kept} of {tries} episodes from '
                     f'{task_kwargs["init"]} grasps; {episodes} were asked for')
  return np.array(observations), np.array(actions)
