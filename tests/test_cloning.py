"""The warm start's demonstrations: the scripted gait's clean actions on the policy's inputs."""

import numpy as np
import pytest

from agents.ppo import cloning
from agents.ppo import collection
from agents.ppo import config as config_module
from dmgait import suite
from tests import conftest

STEPS = 600  # A whole 30 s episode of 50 ms control steps.


@pytest.mark.parametrize('init', ['fixed', 'sgs'])
def test_demonstrations_are_whole_held_episodes_of_policy_inputs(init):
  task_kwargs = dict(init=init)
  if init == 'sgs':
    task_kwargs['bank_size'] = conftest.BANK_SIZE
  observations, actions = cloning.scripted_gait_demonstrations(
      'gait_sphere_z', task_kwargs, config_module.PPOConfig(), 1, 0.1, seed=0)
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=task_kwargs)
  size = sum(int(np.prod(env.observation_spec()[k].shape))
             for k in collection.observation_keys(env))
  env.close()
  # From SGS grasps, dropped tries are left out: what is kept is held to the end.
  assert observations.shape == (STEPS, size)
  assert actions.shape == (STEPS, 15)
  assert np.abs(actions).max() <= 1.0


def test_too_few_held_episodes_is_a_clear_error(monkeypatch):
  monkeypatch.setattr(cloning, 'SGS_RECENTRE', 0.0)  # The open-loop gait drops SGS grasps.
  monkeypatch.setattr(cloning, '_MAX_TRIES', 1)
  with pytest.raises(ValueError, match=r'held only \d of \d+ episodes from sgs grasps'):
    cloning.scripted_gait_demonstrations(
        'gait_sphere_z', dict(init='sgs', bank_size=conftest.BANK_SIZE),
        config_module.PPOConfig(), 3, 0.1, seed=1)
