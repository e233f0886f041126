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

from dmgait import _control_step


class FingertipTouch:
  """Per-fingertip contact readings, refreshed once per control step.

  The readings are a few dozen numbers, so `update`'s arithmetic is C's
  (`dmgait/_control_step.c`): numpy calls, or Python floats, would cost more
  than the arithmetic.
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
    self._start, self._dim = start, dim
    # The palm is welded to the world, so the hand frame is fixed: cache it,
    # or none where it is the world's (as in dmgait's arena).
    frame = np.concatenate([physics.data.site_xpos[frame_site_id],
                            physics.data.site_xmat[frame_site_id]])
    self._frame = None if np.array_equal(frame, [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]) else frame

  def update(self, physics, random_state):
    """Reads the current contacts into `positions`, `forces` and `normals`."""
    tips = self._num_tips
    position_noise = (random_state.normal(0.0, self._position_noise, 3 * tips)
                      if self._position_noise else None)
    force_noise = (random_state.normal(0.0, self._force_noise, tips)
                   if self._force_noise else None)
    # New arrays each step: an observation may still hold the last ones.
    self.positions, self.forces, self.normals = (
        np.empty((tips, 3)), np.empty(tips), np.empty((tips, 3)))
    _control_step.touch(physics.data.ptr.sensordata, self._start, tips, self._dim,
                        self._frame, position_noise, force_noise,
                        self.positions, self.forces, self.normals)
