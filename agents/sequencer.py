"""Re-orientation by running the axis policies in sequence (the paper's Sec. III).

An Acme `core.Actor` for the `reorient_<object>` tasks. At the first step it
plans the turn from the object's orientation to the target as turns about the
hand's z and x axes (`reorientation.plan`), the quickest at the policies'
measured rates, then runs the policy of each turn's axis until the turn is
made. What tells it a turn is made is its `sensing`:

- 'object': the object's orientation, as a camera would give it (the task's
  `object_orientation` observable). Each step's turn about the axis is
  summed; after the last turn it plans again from where the object is, so a
  turn made off its axis is corrected.
- 'hand': only what the hand senses. Each turn lasts its angle over its
  policy's rate (dead reckoning), and the plan is never revised; the
  orientation is read once, at the start, as the command "turn by this much".

With either, a grasp that weakens (fewer than three fingertips sensing a
contact, read from the hand's touch) hands control to the z-axis gait policy,
the one trained from the grasps that SGS starts from, until three fingertips
hold again; the turn in progress then goes on.
"""

from acme import core
import numpy as np

from dmgait import reorientation
from dmgait import task as task_module

SENSING = ('object', 'hand')
# Fewer fingertips than this sensing a contact is a weakened grasp.
_HELD_CONTACTS = 3
# The axes the policies turn about, in the hand frame.
AXES = dict(x=np.array([1.0, 0.0, 0.0]), z=np.array([0.0, 0.0, 1.0]))


def _matrix(observation, key):
  return np.asarray(observation[key], float).reshape(3, 3)


class Sequencer(core.Actor):
  """Runs axis policies, one turn after another, towards the task's target."""

  def __init__(self, policies, rates, sensing='object'):
    """Builds the sequencer.

    Args:
      policies: the axis policies, `core.Actor`s by axis name ('z', 'x').
      rates: each policy's measured turning rate (rad/s), by axis name.
      sensing: one of `SENSING`.
    """
    if sensing not in SENSING:
      raise ValueError(f'Unknown sensing {sensing!r}; allowed: {", ".join(SENSING)}.')
    if 'z' not in policies:
      raise ValueError('the sequencer needs the z-axis gait policy, which also recovers grasps')
    if set(rates) != set(policies) or min(rates.values()) <= 0:
      raise ValueError(f'every policy needs a positive rate; policies {sorted(policies)}, '
                       f'rates {rates}')
    self._policies = policies
    self._rates = rates
    self._sensing = sensing
    self.turns = []  # The plan's turns still to make, the current one first.
    self.planned_turns = []  # The first plan, whole.
    self.axis = None  # The axis of the policy that acted last.
    self.recoveries = 0  # Steps in which the z policy held a weakened grasp.
    self.turns_made = 0

  @property
  def predicted_seconds(self):
    """The first plan's duration at the policies' rates."""
    return sum(angle / self._rates[axis] for axis, angle in self.planned_turns)

  def _plan(self, orientation, target, replan=False):
    rotation = target @ orientation.T
    turns = reorientation.plan(rotation, self._rates)
    if turns is None and replan:  # With z alone, the turn about z that is left.
      twist = np.arctan2(rotation[1, 0] - rotation[0, 1], rotation[0, 0] + rotation[1, 1])
      turns = [('z', float(twist) % (2 * np.pi))]
    if turns is None:
      raise ValueError(f'policies about {", ".join(sorted(self._rates))} cannot make this '
                       'turn; a re-orientation off the z axis needs the x-axis policy too')
    self.turns = [[axis, angle] for axis, angle in turns]

  def observe_first(self, timestep):
    self._orientation = _matrix(timestep.observation, 'object_orientation')
    self._target = _matrix(timestep.observation, 'target_orientation')
    self._plan(self._orientation, self._target)
    self.planned_turns = [tuple(t) for t in self.turns]
    self.axis = None
    self.recoveries = 0
    self.turns_made = 0

  def select_action(self, observation):
    contacts = int(np.count_nonzero(np.asarray(observation['hand/fingertip_contact_forces'])))
    if contacts < _HELD_CONTACTS:
      self.axis = 'z'
      self.recoveries += 1
    elif self.turns:
      self.axis = self.turns[0][0]
    else:  # Nothing left to turn (sensing 'hand'): hold the set-points.
      self.axis = None
      return np.zeros(len(observation['hand/joint_setpoints']))
    return self._policies[self.axis].select_action(observation)

  def observe(self, action, next_timestep):
    del action  # Unused.
    if self._sensing == 'hand':
      if self.turns and self.axis == self.turns[0][0]:
        self._turned(self._rates[self.axis] * task_module.CONTROL_TIMESTEP)
      return
    orientation = _matrix(next_timestep.observation, 'object_orientation')
    if self.turns and self.axis == self.turns[0][0]:
      step = reorientation.rotation_vector(orientation @ self._orientation.T)
      self._turned(float(step @ AXES[self.axis]))
    self._orientation = orientation
    if not self.turns:
      self._plan(orientation, self._target, replan=True)

  def _turned(self, angle):
    self.turns[0][1] -= angle
    if self.turns[0][1] <= 0:
      self.turns.pop(0)
      self.turns_made += 1

  def update(self, wait=False):
    del wait  # The axis policies are fixed.
