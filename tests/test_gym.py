"""Every registered task as a Gymnasium environment, through Shimmy, passes Gymnasium's checker."""

import gymnasium
from gymnasium.utils import env_checker
import numpy as np
import pytest

from dmgait import gym
from dmgait import suite
from tests.conftest import BANK_SIZE


@pytest.mark.parametrize('task_name', [task for _, task in suite.ALL_TASKS])
def test_every_task_passes_gymnasiums_env_checker(task_name):
  env = gym.make(task_name, task_kwargs=dict(random=0, bank_size=BANK_SIZE))
  env_checker.check_env(env, skip_render_check=True)
  env.close()


def test_gymnasium_makes_a_registered_task_whose_actions_move_the_set_points():
  env = gymnasium.make('dmgait/gait_sphere_z-v0', task_kwargs=dict(init='fixed'))
  observation, _ = env.reset(seed=0)
  assert observation['hand/joint_setpoints'].shape == (15,)
  assert env.action_space.shape == (15,) and env.action_space.high.max() == 1.0
  moved, *_ = env.step(np.ones(15, np.float32) * 0.5)
  # Half the action scale of a step (0.05 rad), clipped to the joints' ranges.
  change = moved['hand/joint_setpoints'] - observation['hand/joint_setpoints']
  assert change.max() == pytest.approx(0.025) and change.min() >= 0.0
  env.close()
