"""Who touches the object, and whether it is dropped: read once per control step.

The task's reward and termination and the grasp samplers' acceptance test all
read the same `GraspState`, so "held", "touching" and "dropped" mean one thing.
"""

import dataclasses

import numpy as np

# Where the object is held, in the hand frame: above the palm's centre, within
# reach of all five fingertips.
GRASP_CENTRE = (0.0, 0.0, 0.095)
# Farther than this from the grasp centre (m), the object is out of reach.
DROP_DISTANCE = 0.06


@dataclasses.dataclass(frozen=True)
class GraspState:
  angular_velocity: np.ndarray  # The object's w in the hand frame (rad/s).
  fingertips_touching: np.ndarray  # Bool per fingertip: it touches the object.
  other_hand_contact: bool  # A link or the palm touches the object.
  dropped: bool  # Resting on the palm or the table, or out of reach.

  @classmethod
  def empty(cls, num_fingertips):
    """Nothing touching, nothing moving: the state before the first reset."""
    return cls(np.zeros(3), np.zeros(num_fingertips, bool), False, False)

  @property
  def num_contacts(self):
    """n_c: how many fingertips touch the object."""
    return int(self.fingertips_touching.sum())


class GraspMonitor:
  """Classifies the object's contacts: fingertip i, other hand part, or support.

  The object is dropped when it touches the palm or anything outside the hand
  (the table), or its centre is more than `DROP_DISTANCE` from `GRASP_CENTRE`.
  """

  def __init__(self, hand, obj):
    self._hand = hand
    self._object = obj

  def after_compile(self, physics):
    ngeom = physics.model.ngeom
    tips = physics.bind(self._hand.fingertips).element_id
    hand = physics.bind(self._hand.mjcf_model.find_all('geom')).element_id
    self._num_tips = len(tips)
    self._tip_of_geom = np.full(ngeom, -1)
    self._tip_of_geom[tips] = np.arange(len(tips))
    self._is_other_hand = np.zeros(ngeom, bool)
    self._is_other_hand[hand] = True
    self._is_other_hand[tips] = False
    self._is_support = np.ones(ngeom, bool)
    self._is_support[hand] = False
    self._is_support[physics.bind(self._hand.palm).element_id] = True
    self._object_geom = physics.bind(self._object.geom).element_id
    frame = physics.bind(self._hand.palm_frame)
    self._frame_site = frame.element_id
    self._centre_world = frame.xpos + frame.xmat.reshape(3, 3) @ GRASP_CENTRE

  def read(self, physics):
    """Returns the `GraspState` of the current contacts and velocities."""
    data = physics.data
    touching = np.zeros(self._num_tips, bool)
    other = support = False
    ncon = data.ncon
    if ncon:
      geoms = data.contact.geom[:ncon]
      on_object = geoms == self._object_geom
      partner = np.where(on_object[:, 0], geoms[:, 1], geoms[:, 0])
      partner = partner[on_object.any(axis=1)]
      tips = self._tip_of_geom[partner]
      touching[tips[tips >= 0]] = True
      other = bool(self._is_other_hand[partner].any())
      support = bool(self._is_support[partner].any())
    offset = data.xpos[self._object.body_id] - self._centre_world
    frame_rot = data.site_xmat[self._frame_site].reshape(3, 3)
    return GraspState(
        angular_velocity=self._object.velocity(physics)[:3] @ frame_rot,
        fingertips_touching=touching,
        other_hand_contact=other,
        dropped=support or bool(offset @ offset > DROP_DISTANCE**2))
