"""Directions and rotations in the hand frame, shared by the samplers, the metrics and the gait."""

import mujoco
import numpy as np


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


def turn_about(axis, before, after):
  """The angle (rad) about `axis` of the small rotation from `before` to `after`.

  Orientations are quaternions in the frame of the unit `axis`; summed over
  control steps this is the integral of w.k that the reward collects.
  """
  change, spin = np.zeros(4), np.zeros(3)
  mujoco.mju_negQuat(change, before)
  mujoco.mju_mulQuat(change, after, change.copy())
  mujoco.mju_quat2Vel(spin, change, 1.0)
  return float(spin @ axis)
