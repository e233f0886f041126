"""How the hand is mounted in the world: palm up, sideways, down, any rotation, or random.

The hand stays where it is in the simulation and gravity turns instead, by the
inverse of the hand's turn: the same physics as the hand turned in the world
with the object held by the fingers alone, and every observation, camera and
video stays in the hand's frame. A turn is of the world's axes, from palm up
(the hand frame's z up): `sideways` turns the hand a quarter turn about x
(the palm faces -y, gravity is along the hand's -y), `down` half a turn.
"""

import math

import numpy as np

from dmgait import geometry

NAMED = ('up', 'sideways', 'down')
RANDOM = 'random'
GRAVITY = np.array([0.0, 0.0, -9.81])


def about_x(angle):
  """The hand turned by `angle` (rad) about its x axis: palm up at 0, sideways at π/2, down at π."""
  c, s = math.cos(angle), math.sin(angle)
  return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


_ROTATIONS = dict(up=np.eye(3), sideways=about_x(math.pi / 2), down=about_x(math.pi))


def checked(value):
  """`value` as a task option records it: a name, 'random', or a rotation matrix as lists.

  A rotation may be given as a 3x3 matrix or a unit quaternion (w, x, y, z).

  Raises:
    ValueError: for anything else, saying what is allowed.
  """
  if isinstance(value, str):
    if value not in NAMED + (RANDOM,):
      raise ValueError(f'Unknown hand_orientation {value!r}; allowed: {", ".join(NAMED)}, '
                       f'{RANDOM}, a rotation matrix or a unit quaternion (w, x, y, z).')
    return value
  try:
    given = np.asarray(value, float)
  except (TypeError, ValueError):
    given = np.zeros(0)
  if given.shape == (4,) and abs(np.linalg.norm(given) - 1) < 1e-6:
    given = geometry.quat_matrix(given)
  if (given.shape != (3, 3) or not np.allclose(given @ given.T, np.eye(3), atol=1e-6)
      or np.linalg.det(given) < 0):
    raise ValueError(f'hand_orientation must be one of {", ".join(NAMED)}, {RANDOM}, a '
                     f'rotation matrix or a unit quaternion (w, x, y, z); got {value!r}.')
  return given.tolist()


def rotation(value, random_state):
  """The hand's turn in the world for an episode: `value` (as `checked` gives it), drawn if random."""
  if value == RANDOM:
    return geometry.random_rotation(random_state)
  return _ROTATIONS[value] if isinstance(value, str) else np.asarray(value)


def gravity(turn):
  """The simulation's gravity for a hand turned by `turn` (a rotation matrix) in the world."""
  return np.asarray(turn).T @ GRAVITY
