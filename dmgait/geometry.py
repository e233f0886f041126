"""Directions and rotations in the hand frame, shared by the samplers, the metrics and the gait."""

import math

import mujoco
import numpy as np

# MuJoCo's mjMINVAL: below it a vector has no direction.
_MIN_NORM = 1e-15


def directions(azimuth, height=0.0):
  """Unit vectors of the hand frame at each `azimuth` (rad about z), rising `height` per unit out."""
  vectors = np.stack([np.cos(azimuth), np.sin(azimuth),
                      np.broadcast_to(height, np.shape(azimuth))], axis=1)
  return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)


def axis_angle_quat(axis, angle):
  """The unit quaternion of a turn by `angle` (rad) about the unit `axis`."""
  quat = np.zeros(4)
  mujoco.mju_axisAngle2Quat(quat, np.asarray(axis, float), angle)
  return quat


def mul_quat(a, b):
  """The quaternion product a * b."""
  out = np.zeros(4)
  mujoco.mju_mulQuat(out, a, b)
  return out


def random_rotation(random_state):
  """A rotation matrix drawn uniformly over rotations (a normalised Gaussian quaternion)."""
  w, x, y, z = random_state.normal(size=4).tolist()
  norm = math.sqrt(w * w + x * x + y * y + z * z)
  w, x, y, z = w / norm, x / norm, y / norm, z / norm
  return np.array([
      [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def quat_matrix(quat):
  """The rotation matrix of a unit quaternion (w, x, y, z)."""
  matrix = np.zeros(9)
  mujoco.mju_quat2Mat(matrix, np.asarray(quat, float))
  return matrix.reshape(3, 3)


def _floats(vector):
  return vector.tolist() if isinstance(vector, np.ndarray) else vector


def turn_about(axis, before, after):
  """The angle (rad) about `axis` of the small rotation from `before` to `after`.

  Orientations are quaternions in the frame of the unit `axis`; summed over
  control steps this is the integral of w.k that the reward collects. It is
  MuJoCo's `mju_quat2Vel` of after * before^-1 over unit time, on Python
  floats: the metrics take it at every control step, where four MuJoCo calls
  on numpy arrays cost several times the arithmetic.
  """
  kx, ky, kz = _floats(axis)
  bw, bx, by, bz = _floats(before)
  aw, ax, ay, az = _floats(after)
  # after * conjugate(before).
  w = aw * bw + ax * bx + ay * by + az * bz
  x = -aw * bx + ax * bw - ay * bz + az * by
  y = -aw * by + ax * bz + ay * bw - az * bx
  z = -aw * bz - ax * by + ay * bx + az * bw
  sin_half = math.sqrt(x * x + y * y + z * z)
  if sin_half < _MIN_NORM:  # No rotation axis: mju_quat2Vel turns about x by ~0.
    return 0.0
  angle = 2.0 * math.atan2(sin_half, w)
  if angle > math.pi:
    angle -= 2.0 * math.pi
  return angle * (x * kx + y * ky + z * kz) / sin_half
