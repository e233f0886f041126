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
    data = self._data
    for _ in range(self._iterations):
      data.qpos[self._qpos_index] = q
      mujoco.mj_kinematics(self._model, data)
      mujoco.mj_comPos(self._model, data)
      errors = targets - data.site_xpos[self._site_ids]
      if np.abs(errors).max() < self._tolerance:
        break
      for finger, site in enumerate(self._site_ids):
        mujoco.mj_jacSite(self._model, data, self._jacobian, None, site)
        jac = self._jacobian[:, self._dof_index[finger]]
        step = jac.T @ np.linalg.solve(
            jac @ jac.T + self._damping * np.eye(3), errors[finger])
        q[finger] = np.clip(q[finger] + step, self._range[finger, :, 0],
                            self._range[finger, :, 1])
    return q.ravel()
