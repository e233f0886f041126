"""The hand's mirror symmetry: the reflection y -> -y of the hand frame.

The hand (`xml/hand.xml`) is symmetric about its xz-plane: finger i's mirror
image is finger -i (mod 5; finger 0 is its own), its roll joint turning the
other way and its flexion joints alike. Gravity (-z) lies in that plane, and
every object is its own mirror image. So a policy seen in the mirror (the
observations mirrored in, its actions mirrored out) acts as the mirror image
of the policy: an angular velocity is an axial vector, whose x and z flip
under y -> -y, so a policy turning about +z turns about -z in the mirror, and
one about +x turns about -x. Two trained policies are then four.
"""

import numpy as np

from dmgait import hand

# Finger i's mirror image.
FINGERS = tuple((-i) % hand.NUM_FINGERS for i in range(hand.NUM_FINGERS))
# Per finger, its joints (roll, proximal flexion, distal flexion): the roll turns the other way.
_JOINT_SIGNS = np.array([-1.0, 1.0, 1.0])
# A vector in the hand frame: y flips.
_VECTOR_SIGNS = np.array([1.0, -1.0, 1.0])
_REFLECTION = np.diag(_VECTOR_SIGNS)


def joints(values):
  """Per-joint values (..., 15), finger by finger: a q, a set-point or an action."""
  values = np.asarray(values, float)
  rows = values.reshape(values.shape[:-1] + (hand.NUM_FINGERS, -1))
  return (rows[..., FINGERS, :] * _JOINT_SIGNS).reshape(values.shape)


def fingertip_scalars(values):
  """Per-fingertip values (..., 5), such as normal forces."""
  return np.asarray(values, float)[..., FINGERS]


def vector(values):
  """A vector in the hand frame (..., 3), such as the object's position."""
  return np.asarray(values, float) * _VECTOR_SIGNS


def fingertip_vectors(values):
  """Per-fingertip vectors in the hand frame (..., 5, 3), such as contact positions."""
  return vector(np.asarray(values, float)[..., FINGERS, :])


def orientation(flat_matrix):
  """A flattened rotation matrix in the hand frame: its mirror image, a rotation again."""
  matrix = np.asarray(flat_matrix, float).reshape(3, 3)
  return (_REFLECTION @ matrix @ _REFLECTION).ravel()


_BY_KEY = {
    'hand/joint_positions': joints,
    'hand/joint_setpoints': joints,
    'hand/fingertip_contact_forces': fingertip_scalars,
    'hand/fingertip_contact_positions': fingertip_vectors,
    'hand/fingertip_contact_normals': fingertip_vectors,
    'object_orientation': orientation,
    'target_orientation': orientation,
    'object_position': vector,
    'orientation_error': np.asarray,  # An angle: the mirror leaves it.
}
KEYS = tuple(_BY_KEY)


def observation(observation_dict):
  """The mirror image of an observation of the hand's tasks.

  Raises:
    ValueError: for an observable this module does not know how to mirror.
  """
  unknown = sorted(set(observation_dict) - set(_BY_KEY))
  if unknown:
    raise ValueError(f'no mirror image for observables {unknown}; mirrored are: '
                     f'{", ".join(KEYS)}')
  return type(observation_dict)(
      (key, _BY_KEY[key](value)) for key, value in observation_dict.items())
