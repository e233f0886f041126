"""Every registered task, the dm_control suite way: specs, observations, rewards, seeds."""

from absl.testing import absltest
from dm_env import test_utils
import numpy as np
import pytest

from dmgait import suite
from tests.conftest import BANK_SIZE

STEPS = 30


def _rollout(env, seed):
  rng = np.random.RandomState(seed)
  spec = env.action_spec()
  timesteps = [env.reset()]
  for _ in range(STEPS):
    timesteps.append(env.step(rng.uniform(spec.minimum, spec.maximum, spec.shape)))
    if timesteps[-1].last():
      break
  return timesteps


SHAPES = ('sphere', 'cylinder', 'cube', 'icosahedron', 'dodecahedron')
HELD_OUT = ('box_175', 'ellipsoid_egg', 'capsule_20', 'frustum', 'hull_100', 'hull_101')


def test_all_tasks_are_every_object_and_axis_its_reorientation_and_the_novel_shapes():
  names = {task for _, task in suite.ALL_TASKS}
  assert names == ({f'gait_{shape}_{axis}' for shape in SHAPES for axis in 'xyz'}
                   | {f'reorient_{shape}' for shape in SHAPES}
                   | {f'gait_{shape}_z' for shape in HELD_OUT} | {'gait_training_shapes_z'})
  assert {domain for domain, _ in suite.ALL_TASKS} == {'hand'}


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
class TestTask:

  def test_specs_and_observations(self, make_env, domain, task):
    env = make_env(task)
    action_spec = env.action_spec()
    assert action_spec.shape == (15,)
    np.testing.assert_array_equal(action_spec.minimum, -1.0)
    np.testing.assert_array_equal(action_spec.maximum, 1.0)
    obs_spec = env.observation_spec()
    hand = {'hand/joint_positions', 'hand/joint_setpoints',
            'hand/fingertip_contact_positions', 'hand/fingertip_contact_forces',
            'hand/fingertip_contact_normals'}
    # The gaits observe the hand alone; a re-orientation also its goal.
    goal = ({'orientation_error', 'target_orientation', 'object_orientation', 'object_position'}
            if task.startswith('reorient') else set())
    assert set(obs_spec) == hand | goal
    timesteps = _rollout(env, seed=1)
    for timestep in timesteps:
      for name, spec in obs_spec.items():
        spec.validate(timestep.observation[name])
    for timestep in timesteps[1:]:
      assert np.isfinite(timestep.reward)
      assert -np.inf < timestep.reward <= (1.0 if goal else 0.5)
      assert timestep.discount in (0.0, 1.0)
    for name in ('hand/joint_positions', 'hand/joint_setpoints'):
      values = np.array([t.observation[name] for t in timesteps])
      assert np.ptp(values, axis=0).max() > 1e-4, f'{name} is constant'
    forces = np.array([t.observation['hand/fingertip_contact_forces']
                       for t in timesteps])
    assert forces[0].max() > 0, 'the initial grasp touches nothing'

  def test_same_seed_same_episode(self, make_env, domain, task):
    first = _rollout(make_env(task, random=7), seed=3)
    second = _rollout(make_env(task, random=7), seed=3)
    other = _rollout(make_env(task, random=8), seed=3)
    assert len(first) == len(second)
    for a, b in zip(first, second):
      assert a.reward == b.reward
      for name in a.observation:
        np.testing.assert_array_equal(a.observation[name], b.observation[name])
    assert any(
        not np.array_equal(a.observation['hand/joint_positions'],
                           b.observation['hand/joint_positions'])
        for a, b in zip(first, other)), 'another seed gave the same episode'

  def test_bank_holds_stable_grasps(self, make_env, domain, task):
    env = make_env(task)
    env.reset()
    sampler = env.task.initializer
    assert len(sampler.bank['qpos']) == BANK_SIZE
    assert 0.0 < sampler.acceptance_rate <= 1.0
    assert sampler.contact_histogram[:2].sum() == 0
    assert sampler.contact_histogram.sum() == BANK_SIZE


class TestDmEnvConformance(test_utils.EnvironmentTestMixin, absltest.TestCase):
  """dm_env's own conformance checks on one task."""

  def make_object_under_test(self):
    return suite.load('hand', 'gait_cube_z',
                      task_kwargs=dict(random=0, bank_size=BANK_SIZE))
