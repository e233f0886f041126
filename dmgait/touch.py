"""Fingertip touch sensing (the paper's eq. 1) computed from MuJoCo's contacts.

Per fingertip, from its contacts with anything outside the hand: the contact
position (force-weighted mean when there are several), the normal force (sum of
the normal components of `mj_contactForce`) and the contact normal derived from
the sensed position and the known fingertip sphere, all in the hand frame. A
fingertip that touches nothing reads zeros. Sensor noise enters the position and
force before the normal is derived, so position noise reaches the normal as it
does on a real tactile fingertip.
"""

import mujoco
import numpy as np


class FingertipTouch:
  """Per-fingertip contact readings, refreshed once per control step."""

  def __init__(self, num_fingertips, position_noise=0.0, force_noise=0.0):
    """Initializes the sensor.

    Args:
      num_fingertips: how many fingertips the hand has.
      position_noise: standard deviation (m) of Gaussian noise on each component
        of a sensed contact position.
      force_noise: standard deviation of relative Gaussian noise on a sensed
        normal force (0.25 means 25 %).
    """
    self._num_fingertips = num_fingertips
    self._position_noise = float(position_noise)
    self._force_noise = float(force_noise)
    self.positions = np.zeros((num_fingertips, 3))
    self.forces = np.zeros(num_fingertips)
    self.normals = np.zeros((num_fingertips, 3))
    self._wrench = np.zeros(6)

  def after_compile(self, physics, fingertip_geom_ids, hand_geom_ids,
                    frame_site_id):
    """Caches the model indices the per-step update needs."""
    ngeom = physics.model.ngeom
    self._tip_of_geom = np.full(ngeom, -1)
    self._tip_of_geom[fingertip_geom_ids] = np.arange(self._num_fingertips)
    self._is_hand_geom = np.zeros(ngeom, bool)
    self._is_hand_geom[hand_geom_ids] = True
    self._tip_geom_ids = np.asarray(fingertip_geom_ids)
    self._frame_site_id = frame_site_id

  def update(self, physics, random_state):
    """Reads the current contacts into `positions`, `forces` and `normals`."""
    self.positions[:] = 0.0
    self.forces[:] = 0.0
    self.normals[:] = 0.0
    data = physics.data
    ncon = data.ncon
    if not ncon:
      return
    geoms = data.contact.geom[:ncon]
    tips = self._tip_of_geom[geoms]
    external = ~self._is_hand_geom[geoms]
    # A contact counts for fingertip i when one side is that fingertip and the
    # other side is not part of the hand.
    tip = np.where(external[:, 1], tips[:, 0], -1)
    tip = np.where(external[:, 0], tips[:, 1], tip)
    sensed = np.flatnonzero(tip >= 0)
    if not sensed.size:
      return
    model_ptr, data_ptr = physics.model.ptr, data.ptr
    touching = np.zeros(self._num_fingertips, bool)
    weighted = np.zeros((self._num_fingertips, 3))
    counts = np.zeros(self._num_fingertips)
    contact_pos = data.contact.pos
    for j in sensed:
      mujoco.mj_contactForce(model_ptr, data_ptr, j, self._wrench)
      i = tip[j]
      touching[i] = True
      self.forces[i] += self._wrench[0]
      weighted[i] += self._wrench[0] * contact_pos[j]
      self.positions[i] += contact_pos[j]
      counts[i] += 1
    idx = np.flatnonzero(touching)
    pushing = self.forces[idx] > 0
    world = np.where(
        pushing[:, None],
        weighted[idx] / np.where(pushing, self.forces[idx], 1.0)[:, None],
        self.positions[idx] / counts[idx, None])
    frame_pos = data.site_xpos[self._frame_site_id]
    frame_rot = data.site_xmat[self._frame_site_id].reshape(3, 3)
    positions = (world - frame_pos) @ frame_rot
    forces = self.forces[idx]
    if self._position_noise:
      positions = positions + random_state.normal(
          0.0, self._position_noise, positions.shape)
    if self._force_noise:
      forces = np.maximum(0.0, forces * (1.0 + random_state.normal(
          0.0, self._force_noise, forces.shape)))
    centres = (data.geom_xpos[self._tip_geom_ids[idx]] - frame_pos) @ frame_rot
    offsets = positions - centres
    lengths = np.linalg.norm(offsets, axis=1, keepdims=True)
    self.positions[:] = 0.0
    self.positions[idx] = positions
    self.forces[idx] = forces
    self.normals[idx] = offsets / np.maximum(lengths, 1e-9)
