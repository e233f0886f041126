"""Writes a video of a rollout, rendered offscreen (OSMesa unless MUJOCO_GL is set).

    python -m dmgait.render gait_cube_z --out cube.mp4 --actions random
    python -m dmgait.render gait_sphere_z --init fixed --actions scripted --seconds 30
"""

import os

os.environ.setdefault('MUJOCO_GL', 'osmesa')  # Before the first mujoco import.

from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import imageio
import numpy as np

from dmgait import frames
from dmgait import scripted_gait
from dmgait import suite

_TASK = flags.DEFINE_string('task', None, 'Task of the hand domain, e.g. gait_cube_z.')
_OUT = flags.DEFINE_string('out', 'rollout.mp4', 'Where to write the video (.mp4).')
_ACTIONS = flags.DEFINE_enum(
    'actions', 'zero', ['zero', 'random', 'scripted'],
    'Zero actions hold the grasp; random ones are uniform; scripted is the '
    'scripted finger gait (z-axis tasks, --init fixed).')
_SECONDS = flags.DEFINE_float('seconds', 5.0, 'Simulated seconds to record.')
_CAMERA = flags.DEFINE_enum('camera', 'close', list(frames.CAMERAS), 'MJCF camera to film.')
_INIT = flags.DEFINE_enum('init', 'sgs', ['sgs', 'fixed'], 'Initial state distribution.')
_SEED = flags.DEFINE_integer('seed', 0, 'Seed of the episode and the random actions.')
_SIZE = flags.DEFINE_list('size', [str(frames.HEIGHT), str(frames.WIDTH)], 'Frame height,width in pixels.')


def record(env, policy, seconds, camera, height, width):
  """Returns the frames of one episode (restarted if it ends early)."""
  images = []
  timestep = env.reset()
  for _ in range(int(round(seconds / env.control_timestep()))):
    images.append(frames.render(env.physics, env.task, camera,
                                f'{env.physics.time():4.1f} s', height, width))
    timestep = env.step(policy(timestep))
    if timestep.last():
      timestep = env.reset()
  return images


def main(argv):
  task = _TASK.value or (argv[1] if len(argv) > 1 else None)
  if task is None:
    raise app.UsageError('Name a task, e.g. python -m dmgait.render gait_cube_z.')
  if _ACTIONS.value == 'scripted' and _INIT.value != 'fixed':
    raise SystemExit('error: --actions scripted starts from the fixed grasp: add --init fixed.')
  try:
    env = suite.load('hand', task, task_kwargs=dict(random=_SEED.value, init=_INIT.value))
    spec = env.action_spec()
    rng = np.random.RandomState(_SEED.value)
    if _ACTIONS.value == 'zero':
      policy = lambda _: np.zeros(spec.shape)
    elif _ACTIONS.value == 'random':
      policy = lambda _: rng.uniform(spec.minimum, spec.maximum, spec.shape)
    else:
      policy = scripted_gait.ScriptedGait(env)
  except ValueError as e:
    raise SystemExit(f'error: {e}') from None
  height, width = (int(s) for s in _SIZE.value)
  try:
    frames = record(env, policy, _SECONDS.value, _CAMERA.value, height, width)
  finally:
    env.close()  # Frees the OSMesa context before interpreter shutdown.
  imageio.mimwrite(_OUT.value, frames, fps=round(1 / env.control_timestep()))
  print(f'Wrote {len(frames)} frames to {_OUT.value}')


if __name__ == '__main__':
  app.run(main)
