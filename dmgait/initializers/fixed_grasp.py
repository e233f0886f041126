"""The paper's baseline initial state: one grasp with all five fingertips."""

import numpy as np

from dmgait import geometry
from dmgait import grasp
from dmgait.initializers import settled_grasps


class FixedGrasp(settled_grasps.SettledGrasps):
  """The paper's baseline: one grasp with all five fingertips on the object.

  The object sits at the grasp centre in its canonical pose; each fingertip is
  placed on the object's equator in its finger's direction, pressed a fraction
  `press` of the touching distance into it, and the grasp is settled once.
  """

  def __init__(self, hand, obj, axis, settle_time=0.5, press=0.1):
    super().__init__(hand, obj, axis, settle_time)
    self._press = float(press)

  def _make_bank(self, physics, key):
    del key  # One grasp, built in well under a second: no need for a file.
    position = np.array(grasp.GRASP_CENTRE)
    quaternion = np.array([1.0, 0.0, 0.0, 0.0])
    outward = geometry.directions(self._hand.finger_azimuths)
    reach = (1.0 - self._press) * self.touching_distances(
        physics, position, quaternion, outward)
    targets = position + reach[:, None] * outward
    state = self.settle(physics, position, quaternion, targets)
    if state.num_contacts < len(self._hand.fingertips) or state.dropped:
      raise RuntimeError(f'The fixed grasp of the {self._object.shape} settled with '
                         f'{state.num_contacts} fingertips on it; expected all.')
    return settled_grasps.stack([settled_grasps.snapshot(physics, state)], attempts=1)
