"""Video frames: 640x480, a sky behind the hand, the task's axis drawn and named."""

import numpy as np
import pytest

from dmgait import frames


@pytest.mark.parametrize('task_name', ['gait_cube_z', 'gait_sphere_x'])
def test_a_frame_draws_the_axis_beside_the_object_on_a_light_background(make_env, task_name):
  env = make_env(task_name)
  env.reset()
  image = frames.render(env.physics, env.task).astype(int)
  assert image.shape == (frames.HEIGHT, frames.WIDTH, 3) == (480, 640, 3)
  # The rows above the table's horizon show the sky, not black.
  assert image[40:60, 400:].mean() > 120
  plain = env.physics.render(frames.HEIGHT, frames.WIDTH, camera_id='close').astype(int)
  changed = np.abs(image - plain).sum(-1) > 30
  changed[:40, :320] = False  # The caption box.
  rows, cols = np.nonzero(changed)
  assert len(rows) > 200, 'no arrow'
  # The arrow is blue, and it points along k: up in the frame for z, to the
  # camera's right for x (the 'close' camera looks along (1, 1, -1)/sqrt 3).
  blue = image[changed]
  assert np.median(blue[:, 2] - blue[:, 0]) > 80
  centre_row, centre_col = frames.HEIGHT / 2, frames.WIDTH / 2
  if task_name.endswith('_z'):
    assert rows.mean() < centre_row - 100
  else:
    assert cols.mean() > centre_col + 60


def test_the_axis_is_named_for_the_caption():
  assert frames.axis_name((0.0, 0.0, 1.0)) == '+z'
  assert frames.axis_name((-1.0, 0.0, 0.0)) == '-x'
  assert frames.axis_name((0.6, 0.8, 0.0)) == '[0.6, 0.8, 0.0]'


@pytest.mark.parametrize('camera', frames.CAMERAS)
def test_every_camera_sees_the_object(make_env, camera):
  env = make_env('gait_sphere_x')
  env.reset()
  segmentation = env.physics.render(frames.HEIGHT, frames.WIDTH, camera_id=camera,
                                    segmentation=True)
  body = env.physics.model.geom_bodyid[segmentation[..., 0].clip(0)]
  seen = (segmentation[..., 1] == 5) & (body == env.task.object.body_id)  # 5: mjOBJ_GEOM.
  assert seen.sum() > 2000, f'the {camera} camera shows {seen.sum()} pixels of the object'
  assert frames.render(env.physics, env.task, camera).shape == (frames.HEIGHT, frames.WIDTH, 3)
