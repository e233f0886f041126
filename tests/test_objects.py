"""The objects: the paper's five and the novel shapes, each a composable Entity."""

import numpy as np
import pytest

from dm_control import mjcf

from agents.ppo import collection
from agents.ppo import config as config_module
from dmgait import objects
from dmgait import suite
from dmgait.suite import hand
from tests import test_faults


def test_novel_shapes_split_into_training_and_held_out():
  assert len(objects.HELD_OUT) >= 5 and set(objects.HELD_OUT) <= set(objects.NOVEL)
  assert not set(objects.HELD_OUT) & set(objects.TRAINING)
  assert set(objects.HELD_OUT) | set(objects.TRAINING) == set(objects.NOVEL)
  assert not set(objects.NOVEL) & set(objects.SHAPES)
  tasks = {task for _, task in suite.ALL_TASKS}
  assert {f'gait_{shape}_z' for shape in objects.HELD_OUT} <= tasks
  assert not {f'gait_{shape}_z' for shape in objects.TRAINING} & tasks


@pytest.mark.parametrize('shape', objects.ALL_SHAPES)
def test_every_shape_weighs_a_tenth_of_a_kilogram_and_is_the_papers_size(shape):
  world = mjcf.RootElement()
  world.attach(objects.Object(shape).mjcf_model).add('freejoint')  # As the arena holds it.
  physics = mjcf.Physics.from_mjcf_model(world)
  assert physics.model.body_mass[1] == pytest.approx(0.1)
  # MuJoCo's bounding radius within the paper's five's: the sphere's 3.5 cm to the dodecahedron's.
  assert 0.035 <= physics.model.geom_rbound[0] <= 0.068, physics.model.geom_rbound[0]
  assert np.all(physics.model.body_inertia[1] > 0)


def test_a_hull_is_the_same_from_its_seed_and_another_from_another():
  again = objects._hull(100)  # pylint: disable=protected-access
  np.testing.assert_array_equal(objects.NOVEL['hull_100'][1], again)
  assert not np.allclose(objects.NOVEL['hull_100'][1], objects.NOVEL['hull_101'][1])


@pytest.mark.parametrize('shape', objects.HELD_OUT)
def test_the_fingertips_hold_each_held_out_shape_from_sgs(make_env, shape):
  env = make_env(f'gait_{shape}_z')
  held = 0
  for _ in range(3):
    env.reset()
    assert env.task.grasp_state.num_contacts >= 2
    for _ in range(100):  # 1 s of holding still.
      timestep = env.step(np.zeros(15))
      if timestep.last():
        break
    held += not env.task.grasp_state.dropped
  assert held >= 2, shape


def test_the_training_shapes_task_draws_a_shape_each_episode_from_its_seed(make_env):
  def shapes_and_starts(seed):
    env = make_env('gait_training_shapes_z', random=seed)
    drawn = []
    for _ in range(24):
      timestep = env.reset()
      assert env.task.object.shape == env.shape
      drawn.append((env.shape, timestep.observation['hand/joint_positions'].copy()))
    return drawn

  first, again = shapes_and_starts(3), shapes_and_starts(3)
  names = [shape for shape, _ in first]
  assert len(set(names)) >= 8 and set(names) <= set(hand.TRAINING_SHAPES)
  assert not set(names) & set(objects.HELD_OUT)
  assert names == [shape for shape, _ in again]
  for (_, a), (_, b) in zip(first, again):
    np.testing.assert_array_equal(a, b)


def test_a_worker_collects_the_same_segment_of_the_mixture_from_the_same_seeds():
  config = config_module.PPOConfig(unroll_length=120, hidden_sizes=(16, 16),
                                   training_episode_seconds=1.0)
  worker = collection.Worker('gait_training_shapes_z', dict(bank_size=12), config, seed=0,
                             index=0)
  variables = test_faults._variables(config)  # pylint: disable=protected-access
  segments = [worker.collect(variables, iteration)['segment'] for iteration in (0, 1, 0)]
  np.testing.assert_array_equal(segments[0]['observation'], segments[2]['observation'])
  assert not np.array_equal(segments[0]['observation'], segments[1]['observation'])


def test_a_mixture_names_the_objects_own_observables_alike(make_env):
  env = make_env('gait_training_shapes_z', log_observables=True)
  assert {'object/position', 'object/orientation'} <= set(env.observation_spec())
  for _ in range(4):
    timestep = env.reset()
    assert timestep.observation.keys() == env.observation_spec().keys()
    timestep = env.step(np.zeros(15))
    np.testing.assert_array_equal(timestep.observation['object/position'],
                                  env.physics.data.xpos[env.task.object.body_id])
