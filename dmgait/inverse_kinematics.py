"""Joint angles that put fingertips at target points: damped least squares per finger."""

import mujoco
import numpy as np

_START_POSTURE = (0.0, 0.3, 0.6)  # roll, proximal, distal (rad): away from singularity.


class FingertipIK:
  """Solves the 3-joint inverse kinematics of every finger on a scratch copy of the data.

  Working on its own `MjData` leaves the simulation's state untouched.
  """

  def __init__(self, physics, hand, iterations=60, damping=1e-4, tolerance=1e-4):
    self._model = physics.model.ptr
    self._data = mujoco.MjData(self._model)
    joints = physics.bind(hand.joints)
    self._qpos_index = np.array(joints.qposadr).reshape(len(hand.fingertips), -1)
    self._dof_index = np.array(joints.dofadr).reshape(len(hand.fingertips), -1)
    self._range = np.array(joints.range).reshape(len(hand.fingertips), -1, 2)
    self._site_ids = [
        physics.bind(hand.mjcf_model.find('site', geom.name)).element_id
        for geom in hand.fingertips]
    self._iterations = iterations
    self._damping = damping
    self._tolerance = tolerance
    self._jacobian = np.zeros((3, self._model.nv))

  def solve(self, targets):
    """Returns the 15 joint angles that bring fingertip centres nearest `targets`.

    Args:
      targets: (5, 3) world positions of the fingertip sphere centres.
    """
    q = np.tile(_START_POSTURE, (len(self._site_ids), 1))
    q = np.clip(q, self._range[..., 0], self._range[..., 1])
    for _ in range(self._iterations):
      errors = targets - self.fingertips(q)
      if np.abs(errors).max() < self._tolerance:
        break
      for finger in range(len(self._site_ids)):
        q[finger] = np.clip(q[finger] + self._step(finger, errors[finger]),
                            self._range[finger, :, 0], self._range[finger, :, 1])
    return q.ravel()

  def fingertips(self, q):
    """(5, 3) world positions of the fingertip centres at joint angles `q` (15)."""
    self._data.qpos[self._qpos_index] = np.reshape(q, self._qpos_index.shape)
    mujoco.mj_kinematics(self._model, self._data)
    mujoco.mj_comPos(self._model, self._data)
    return self._data.site_xpos[self._site_ids].copy()

  def displace(self, q, displacements):
    """The 15 joint-angle changes that move each fingertip centre by `displacements` (5, 3).

    To first order, from joint angles `q`: one damped least-squares step per finger.
    """
    self.fingertips(q)
    return np.concatenate([self._step(finger, displacement)
                           for finger, displacement in enumerate(displacements)])

  def _step(self, finger, displacement):
    """A finger's joint changes for a small fingertip displacement, at the data's kinematics."""
    mujoco.mj_jacSite(self._model, self._data, self._jacobian, None, self._site_ids[finger])
    jac = self._jacobian[:, self._dof_index[finger]]
    return jac.T @ np.linalg.solve(jac @ jac.T + self._damping * np.eye(3), displacement)
