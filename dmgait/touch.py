"""Fingertip touch sensing (the paper's eq. 1) from MuJoCo's contact sensors.

Per fingertip, from every contact it makes (with the object, or another
fingertip): the contact position (force-weighted mean when there are several),
the normal force (the sum of the contacts' normal forces, as `mj_contactForce`
gives them) and the contact normal derived from the sensed position and the
known fingertip sphere, all in the hand frame. A fingertip that touches nothing
reads zeros. Sensor noise enters the position and force before the normal is
derived, so position noise reaches the normal as it does on a real tactile
fingertip.
"""

import numpy as np

# Each slot of a `contact` sensor with data="found force pos": found, the
# contact-frame force (normal first), the world position.
_SLOT = 7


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
    self._position_noise = float(position_noise)
    self._force_noise = float(force_noise)
    self.positions = np.zeros((num_fingertips, 3))
    self.forces = np.zeros(num_fingertips)
    self.normals = np.zeros((num_fingertips, 3))

  def after_compile(self, physics, sensors, fingertip_geom_ids, frame_site_id):
    """Caches where the sensors' readings and the frames live.

    Args:
      physics: the compiled simulation.
      sensors: one `contact` sensor per fingertip, adjacent in sensordata.
      fingertip_geom_ids: the fingertip sphere geoms.
      frame_site_id: the site whose frame is the hand frame.
    """
    bound = physics.bind(sensors)
    start, dim = int(bound.adr[0]), int(bound.dim[0])
    if list(bound.adr) != list(range(start, start + dim * len(sensors), dim)):
      raise ValueError('Fingertip contact sensors must be adjacent and alike.')
    self._readings = slice(start, start + dim * len(sensors))
    self._shape = (len(sensors), dim // _SLOT, _SLOT)
    self._tip_centres = np.asarray(fingertip_geom_ids)
    # The palm is welded to the world, so the hand frame is fixed: cache it.
    self._frame_pos = physics.data.site_xpos[frame_site_id].copy()
    self._frame_rot = physics.data.site_xmat[frame_site_id].reshape(3, 3).copy()

  def update(self, physics, random_state):
    """Reads the current contacts into `positions`, `forces` and `normals`."""
    data = physics.data.ptr
    readings = data.sensordata[self._readings].reshape(self._shape)
    found = readings[..., 0] > 0
    normal_force = readings[..., 1] * found
    forces = normal_force.sum(axis=1)
    touching = found[:, :1]  # Slots fill in order: the first says if any.
    # Force-weighted mean position; the tiny weight makes it a plain mean while
    # the forces are still zero.
    weight = normal_force + 1e-12 * found
    world = np.einsum('ij,ijk->ik', weight, readings[..., 4:7])
    world /= np.maximum(weight.sum(axis=1, keepdims=True), 1e-300)
    positions = (world - self._frame_pos) @ self._frame_rot
    if self._position_noise:
      positions += random_state.normal(0.0, self._position_noise, positions.shape)
    if self._force_noise:
      forces = np.maximum(0.0, forces * (1.0 + random_state.normal(
          0.0, self._force_noise, forces.shape)))
    offsets = positions - (
        data.geom_xpos[self._tip_centres] - self._frame_pos) @ self._frame_rot
    lengths = np.sqrt(np.einsum('ij,ij->i', offsets, offsets))[:, None]
    self.positions = positions * touching
    self.forces = forces * touching[:, 0]
    self.normals = offsets * (touching / np.maximum(lengths, 1e-12))
