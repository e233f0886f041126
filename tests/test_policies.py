"""The shipped policies: each is its run's greedy policy, loaded without JAX."""

import numpy as np
import pytest

from agents import export_policies
from agents import sequencer
from agents.ppo import collection
from agents.ppo import loading
from dmgait import objects
from dmgait import policies
from dmgait import suite

AXIS_POLICIES = [f'gait_{shape}_{axis}' for shape in objects.SHAPES for axis in ('z', 'x')]


def test_the_ten_axis_policies_and_every_pair_ship():
  pairs = [f'reorient_{shape}/{axis}' for shape in objects.SHAPES for axis in ('z', 'x')]
  assert policies.available() == tuple(sorted(AXIS_POLICIES + pairs))


@pytest.mark.parametrize('name', policies.available())
def test_a_shipped_policy_is_its_runs_latest_export(name, tmp_path):
  """Re-exported from the committed run, the same weights, normaliser and options."""
  shipped = policies.load(name)
  assert shipped.run == export_policies.shipped_runs()[name]
  (tmp_path / 'p.npz').write_bytes(export_policies.export(shipped.run))
  with np.load(tmp_path / 'p.npz', allow_pickle=False) as fresh, \
       np.load(policies._data() / policies._index()[name], allow_pickle=False) as stored:
    assert sorted(fresh.files) == sorted(stored.files)
    for key in fresh.files:
      np.testing.assert_array_equal(fresh[key], stored[key], err_msg=key)


@pytest.mark.parametrize('name', AXIS_POLICIES)
def test_a_shipped_policy_acts_as_its_run_does(name):
  """Step for step the greedy actor of `agents/evaluate.py`, on the task it names."""
  policy = policies.load(name)
  settings, config, saved = loading.load_run(policy.run)
  assert (policy.task, policy.task_kwargs) == (settings['task'], loading.task_kwargs(settings))
  env = suite.load('hand', policy.task, task_kwargs=dict(policy.task_kwargs, random=0,
                                                          bank_size=20))  # A small SGS bank.
  actor = loading.greedy_actor(config, saved, collection.observation_keys(env),
                               env.action_spec().shape[0])
  timestep = env.reset()
  for _ in range(40):
    action = policy(timestep.observation)
    np.testing.assert_array_equal(action, actor.select_action(timestep.observation))
    timestep = env.step(action)
  env.close()


def test_a_pair_is_what_the_sequencer_runs():
  for shape in objects.SHAPES:
    pair = sequencer.pair(shape)
    for axis in ('z', 'x'):
      assert policies.load(f'reorient_{shape}/{axis}').run == pair[axis]


def test_an_unknown_policy_is_refused_with_the_list():
  with pytest.raises(ValueError, match=r"no shipped policy 'gait_cup_z'; available: gait_cube_x"):
    policies.load('gait_cup_z')


def test_an_observation_without_the_policys_inputs_is_refused():
  policy = policies.load('gait_cube_z')
  env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(observations=('q',), init='fixed'))
  with pytest.raises(ValueError, match='task_kwargs=policy.task_kwargs'):
    policy(env.reset().observation)
