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

import math

import numpy as np

# Each slot of a `contact` sensor with data="found force pos": found, the
# contact-frame force (normal first), the world position.
_SLOT = 7


class FingertipTouch:
  """Per-fingertip contact readings, refreshed once per control step.

  The readings are a few dozen numbers, so `update` works on Python floats:
  a handful of numpy calls per step would cost more than the arithmetic.
  """

  def __init__(self, num_fingertips, position_noise=0.0, force_noise=0.0):
    """Initializes the sensor.

    Args:
      num_fingertips: how many fingertips the hand has.
      position_noise: standard deviation (m) of Gaussian noise on each component
        of a sensed contact position.
      force_noise: standard deviation of relative Gaussian noise on a sensed
        normal force (0.25 means 25 %).
    """
    self._num_tips = num_fingertips
    self._position_noise = float(position_noise)
    self._force_noise = float(force_noise)
    self.positions = np.zeros((num_fingertips, 3))
    self.forces = np.zeros(num_fingertips)
    self.normals = np.zeros((num_fingertips, 3))

  def after_compile(self, physics, contact_sensors, centre_sensors, frame_site_id):
    """Caches where the sensors' readings and the hand frame live.

    Args:
      physics: the compiled simulation.
      contact_sensors: one `contact` sensor per fingertip.
      centre_sensors: one `framepos` sensor per fingertip: its sphere's centre
        in the hand frame. Both lists lie adjacent in sensordata, in this order.
      frame_site_id: the site whose frame is the hand frame.
    """
    contacts, centres = physics.bind(contact_sensors), physics.bind(centre_sensors)
    start, dim = int(contacts.adr[0]), int(contacts.dim[0])
    end = start + dim * self._num_tips
    if (list(contacts.adr) != list(range(start, end, dim))
        or list(centres.adr) != list(range(end, end + 3 * self._num_tips, 3))):
      raise ValueError('Fingertip contact and centre sensors must be adjacent and alike.')
    self._readings = slice(start, end + 3 * self._num_tips)
    self._slots = dim // _SLOT
    # The palm is welded to the world, so the hand frame is fixed: cache it.
    self._frame_pos = physics.data.site_xpos[frame_site_id].tolist()
    self._frame_rot = physics.data.site_xmat[frame_site_id].tolist()

  def update(self, physics, random_state):
    """Reads the current contacts into `positions`, `forces` and `normals`."""
    readings = physics.data.ptr.sensordata[self._readings].tolist()
    tips, slots = self._num_tips, self._slots
    ox, oy, oz = self._frame_pos
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = self._frame_rot
    position_noise = (random_state.normal(0.0, self._position_noise, 3 * tips).tolist()
                      if self._position_noise else None)
    force_noise = (random_state.normal(0.0, self._force_noise, tips).tolist()
                   if self._force_noise else None)
    positions, forces, normals = [0.0] * (3 * tips), [0.0] * tips, [0.0] * (3 * tips)
    for i in range(tips):
      first = i * slots * _SLOT
      if not readings[first]:
        continue  # Touches nothing: zeros.
      force = weight = x = y = z = 0.0
      for slot in range(first, first + slots * _SLOT, _SLOT):
        if not readings[slot]:
          break  # Slots fill in order.
        normal_force = readings[slot + 1]
        # The tiny weight makes the mean plain while the forces are still zero.
        w = normal_force + 1e-12
        force += normal_force
        weight += w
        x += w * readings[slot + 4]
        y += w * readings[slot + 5]
        z += w * readings[slot + 6]
      # Force-weighted mean in the world, then into the hand frame.
      x, y, z = x / weight - ox, y / weight - oy, z / weight - oz
      cx = x * r00 + y * r10 + z * r20
      cy = x * r01 + y * r11 + z * r21
      cz = x * r02 + y * r12 + z * r22
      if position_noise:
        cx += position_noise[3 * i]
        cy += position_noise[3 * i + 1]
        cz += position_noise[3 * i + 2]
      if force_noise:
        force = max(0.0, force * (1.0 + force_noise[i]))
      centre = tips * slots * _SLOT + 3 * i
      nx, ny, nz = (cx - readings[centre], cy - readings[centre + 1],
                    cz - readings[centre + 2])
      length = max(math.sqrt(nx * nx + ny * ny + nz * nz), 1e-12)
      positions[3 * i:3 * i + 3] = cx, cy, cz
      forces[i] = force
      normals[3 * i:3 * i + 3] = nx / length, ny / length, nz / length
    self.positions = np.array(positions).reshape(tips, 3)
    self.forces = np.array(forces)
    self.normals = np.array(normals).reshape(tips, 3)
