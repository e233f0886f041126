"""Who touches the object, and whether it is dropped: read once per control step.

The task's reward and termination and the grasp samplers' acceptance test all
read the same `GraspState`, so "held", "touching" and "dropped" mean one thing.
The readings are MuJoCo sensors, evaluated in C with the rest of the state.
"""

import dataclasses

from dm_control import mjcf
import numpy as np

# Where the object is held, in the hand frame: above the palm's centre, within
# reach of all five fingertips.
GRASP_CENTRE = (0.0, 0.0, 0.095)
# Farther than this from the grasp centre (m), the object is out of reach.
DROP_DISTANCE = 0.06


@dataclasses.dataclass
class GraspState:
  angular_velocity: np.ndarray  # The object's w in the hand frame (rad/s).
  fingertips_touching: np.ndarray  # Bool per fingertip: it touches the object.
  num_contacts: int  # n_c: how many fingertips touch the object.
  other_hand_contact: bool  # A link or the palm touches the object.
  dropped: bool  # Resting on the palm or the table, or out of reach.
  depth: float = 0.0  # How far (m) the object's centre is below the grasp centre; 0 above.

  @property
  def held_by_fingertips(self):
    """Three or more fingertips, and nothing else, hold the object."""
    return self.num_contacts >= 3 and not self.other_hand_contact and not self.dropped

  @classmethod
  def empty(cls, num_fingertips):
    """Nothing touching, nothing moving: the state before the first reset."""
    return cls(np.zeros(3), np.zeros(num_fingertips, bool), 0, False, False)


class GraspMonitor:
  """Sensors on the object, in the hand frame, and the `GraspState` they imply.

  The object is dropped when it touches the palm or anything outside the hand
  (the table), or its centre is more than `DROP_DISTANCE` from `GRASP_CENTRE`.
  """

  def __init__(self, arena, hand, obj):
    """Adds the sensors to the arena's model (call before compiling).

    Args:
      arena: the root entity that holds `hand` and `obj`.
      hand: the `Hand`.
      obj: the `Object`, attached with a free joint.
    """
    root = arena.mjcf_model
    body = mjcf.get_attachment_frame(obj.mjcf_model)
    frame = dict(reftype='site', refname=hand.palm_frame)
    found = dict(geom2=obj.geom, num=1, data='found')
    # Read in this order: position (3), w (3), then contact counts.
    self._sensors = [
        root.sensor.add('framepos', name='object_position', objtype='body',
                        objname=body, **frame),
        root.sensor.add('frameangvel', name='object_angular_velocity',
                        objtype='body', objname=body, **frame),
    ] + [
        root.sensor.add('contact', name=f'object_{tip.name}', geom1=tip, **found)
        for tip in hand.fingertips
    ] + [
        root.sensor.add('contact', name='object_hand',
                        subtree1=hand.mjcf_model.find('body', 'palm'), **found),
        root.sensor.add('contact', name='object_palm', geom1=hand.palm, **found),
        root.sensor.add('contact', name='object_any', geom1=obj.geom, num=1,
                        data='found'),
    ]
    self._num_tips = len(hand.fingertips)

  def after_compile(self, physics):
    bound = physics.bind(self._sensors)
    start = int(bound.adr[0])
    if int(bound.dim.sum()) != 6 + self._num_tips + 3 or list(bound.adr) != sorted(bound.adr):
      raise ValueError('The grasp sensors must be adjacent, in the order added.')
    self._readings = slice(start, start + int(bound.dim.sum()))

  def read(self, physics):
    """Returns the `GraspState` of the current sensor readings."""
    readings = physics.data.ptr.sensordata[self._readings]
    values = readings.tolist()  # Python floats: cheaper than numpy for 14 numbers.
    cx, cy, cz = GRASP_CENTRE
    x, y, z = values[0] - cx, values[1] - cy, values[2] - cz
    tips = values[6:6 + self._num_tips]
    num_contacts = self._num_tips - tips.count(0.0)
    hand, palm, total = values[6 + self._num_tips:]
    return GraspState(
        angular_velocity=readings[3:6].copy(),
        fingertips_touching=readings[6:6 + self._num_tips] > 0,
        num_contacts=num_contacts,
        other_hand_contact=hand > num_contacts,
        dropped=palm > 0 or total > hand or x * x + y * y + z * z > DROP_DISTANCE**2,
        depth=max(0.0, -z))
