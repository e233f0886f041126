"""The objects: the paper's five and the novel shapes, each a composable Entity."""

import numpy as np
import pytest

from dm_control import mjcf

from dmgait import objects
from dmgait import suite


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
