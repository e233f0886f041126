"""A policy's inputs: observations flattened, or each finger's view of the hand.

A z-axis task is symmetric under turning the hand by 72 degrees, which hands
every finger's state to its neighbour. With `finger_shared` the policy's inputs
are the fingers' observations row by row, each in its own finger's frame, and
one MLP maps each finger's view (its own row, then its neighbours' in order
round the hand) to that finger's three set-point changes. What one finger
learns every finger then knows, and a turned state gets the turned action; but
a grasp that looks alike to every finger gets the same move from all of them,
hence the option of each view carrying its finger's index.
"""

import numpy as np

from dmgait import hand

NUM_FINGERS = hand.NUM_FINGERS
# Observations that are vectors in the hand frame: turned into each finger's frame.
VECTOR_KEYS = ('hand/fingertip_contact_normals', 'hand/fingertip_contact_positions',
               'hand/gravity')
# Observations of the whole hand, not one per finger: every finger's row holds them.
HAND_KEYS = ('hand/gravity',)
# The fingers' directions about the hand's z, as `xml/hand.xml` places them.
AZIMUTHS = 2 * np.pi * np.arange(NUM_FINGERS) / NUM_FINGERS


def _to_finger_frames():
  c, s = np.cos(AZIMUTHS), np.sin(AZIMUTHS)
  zero, one = np.zeros(NUM_FINGERS), np.ones(NUM_FINGERS)
  # Rows of R_z(-azimuth): hand-frame vectors to the finger's frame.
  return np.stack([np.stack([c, s, zero], -1), np.stack([-s, c, zero], -1),
                   np.stack([zero, zero, one], -1)], -2)

_TO_FINGER = _to_finger_frames()
# Row j of finger i's view is finger (i + j)'s row.
_VIEW_ORDER = (np.arange(NUM_FINGERS)[:, None] + np.arange(NUM_FINGERS)) % NUM_FINGERS


def finger_shared_for(finger_shared, axis, task_name):
  """Whether to share the policy across fingers: by default where the symmetry holds.

  `finger_shared` None picks it for z-axis tasks and not for the others; True on
  a task about another axis raises ValueError, since no turn of the hand maps
  that task onto itself.
  """
  z_axis = bool(np.allclose(axis, (0.0, 0.0, 1.0)))
  if finger_shared is None:
    return z_axis
  if finger_shared and not z_axis:
    raise ValueError(f'--finger_shared needs a z-axis task (the hand\'s symmetry); {task_name} '
                     f'turns about {np.round(axis, 3).tolist()}')
  return bool(finger_shared)


def finger_rows(observation, keys):
  """(fingers, features): each finger's observations, its vectors in its own frame."""
  rows = []
  for key in keys:
    block = np.asarray(observation[key], np.float64)
    block = (np.broadcast_to(block, (NUM_FINGERS,) + block.shape) if key in HAND_KEYS
             else block.reshape(NUM_FINGERS, -1))
    if key in VECTOR_KEYS:
      block = np.einsum('fij,fj->fi', _TO_FINGER, block)
    rows.append(block)
  return np.concatenate(rows, axis=1)


def views(rows, xp=np, with_index=False):
  """(..., fingers, fingers * features): finger i's row first, then i+1's, round the hand.

  `with_index` ends each view with its finger's index, one-hot: the fingers can
  then take turns, where the symmetric policy must move every finger of a
  symmetric grasp alike.
  """
  if xp is np:  # One gather: an actor's five rolls of one row cost more.
    turned = rows[..., _VIEW_ORDER, :]
  else:
    turned = xp.stack([xp.roll(rows, -i, axis=-2) for i in range(NUM_FINGERS)], axis=-3)
  turned = turned.reshape(turned.shape[:-2] + (-1,))
  if not with_index:
    return turned
  index = xp.broadcast_to(xp.eye(NUM_FINGERS), turned.shape[:-1] + (NUM_FINGERS,))
  return xp.concatenate([turned, index], axis=-1)


def flatten(observation, keys, finger_shared=False):
  """The networks' input: the named observations, flattened and concatenated.

  With `finger_shared` the hand's observations come finger by finger, each in
  its finger's frame (`finger_rows`); privileged ones follow as they are.
  """
  if not finger_shared:
    return np.concatenate([np.ravel(observation[k]) for k in keys])
  hand = [k for k in keys if k.startswith('hand/')]
  return np.concatenate([finger_rows(observation, hand).ravel()] +
                        [np.ravel(observation[k]) for k in keys if k not in hand])


class Flattener:
  """`flatten` for one set of keys, at an actor's every step.

  Turning vectors into the fingers' frames and reordering them by finger is
  linear, so with `finger_shared` it is one product with a matrix made once
  from `flatten` itself: a few microseconds a step instead of a dozen.
  """

  def __init__(self, keys, finger_shared=False):
    self._keys, self._finger_shared = tuple(keys), finger_shared
    self._matrix = None

  def __call__(self, observation):
    raw = np.concatenate([np.ravel(observation[k]) for k in self._keys])
    if not self._finger_shared:
      return raw
    if self._matrix is None or self._matrix.shape[1] != raw.size:
      self._matrix = self._linear_map(observation, raw.size)
    return self._matrix @ raw

  def _linear_map(self, observation, size):
    shapes = [np.shape(observation[k]) for k in self._keys]
    ends = np.cumsum([int(np.prod(shape)) for shape in shapes])
    columns = []
    for unit in np.eye(size):
      parts = np.split(unit, ends[:-1])
      columns.append(flatten({k: part.reshape(shape) for k, part, shape in
                              zip(self._keys, parts, shapes)}, self._keys, True))
    return np.stack(columns, axis=1)
