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
    self._first_slots = [i * dim for i in range(self._num_tips)]
    self._centres = dim * self._num_tips
    # The palm is welded to the world, so the hand frame is fixed: cache it,
    # or none where it is the world's (as in dmgait's arena).
    position = physics.data.site_xpos[frame_site_id].tolist()
    rotation = physics.data.site_xmat[frame_site_id].tolist()
    self._frame = (None if position == [0.0] * 3 and rotation == [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
                   else (position, rotation))

  def update(self, physics, random_state):
    """Reads the current contacts into `positions`, `forces` and `normals`."""
    readings = physics.data.ptr.sensordata[self._readings].tolist()
    tips, slots = self._num_tips, self._slots
    position_noise = (random_state.normal(0.0, self._position_noise, 3 * tips).tolist()
                      if self._position_noise else None)
    force_noise = (random_state.normal(0.0, self._force_noise, tips).tolist()
                   if self._force_noise else None)
    # Positions, then forces, then normals: one array, viewed three ways.
    values = [0.0] * (7 * tips)
    for i, first in enumerate(self._first_slots):
      if not readings[first]:
        continue  # Touches nothing: zeros.
      if slots == 1 or not readings[first + _SLOT]:  # One contact, the usual case.
        force = readings[first + 1]
        w = force + 1e-12  # As in the mean below, so that both give the same bits.
        x = w * readings[first + 4] / w
        y = w * readings[first + 5] / w
        z = w * readings[first + 6] / w
      else:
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
        x, y, z = x / weight, y / weight, z / weight
      if self._frame:  # Force-weighted mean in the world, then into the hand frame.
        (ox, oy, oz), (r00, r01, r02, r10, r11, r12, r20, r21, r22) = self._frame
        x, y, z = x - ox, y - oy, z - oz
        x, y, z = (x * r00 + y * r10 + z * r20, x * r01 + y * r11 + z * r21,
                   x * r02 + y * r12 + z * r22)
      if position_noise:
        x += position_noise[3 * i]
        y += position_noise[3 * i + 1]
        z += position_noise[3 * i + 2]
      if force_noise:
        force = max(0.0, force * (1.0 + force_noise[i]))
      centre = self._centres + 3 * i
      nx, ny, nz = x - readings[centre], y - readings[centre + 1], z - readings[centre + 2]
      length = max(math.sqrt(nx * nx + ny * ny + nz * nz), 1e-12)
      values[3 * i:3 * i + 3] = x, y, z
      values[3 * tips + i] = force
      values[4 * tips + 3 * i:4 * tips + 3 * i + 3] = nx / length, ny / length, nz / length
    values = np.array(values)
    self.positions = values[:3 * tips].reshape(tips, 3)
    self.forces = values[3 * tips:4 * tips]
    self.normals = values[4 * tips:].reshape(tips, 3)
