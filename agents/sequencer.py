"""Re-orientation by running the axis policies in sequence (the paper's Sec. III).

An Acme `core.Actor` for the `reorient_<object>` tasks. At the first step it
plans the turn from the object's orientation to the target as turns about the
hand's z and x axes (`reorientation.plan`), the quickest at the policies'
measured rates, with a first turn not about z (the axis of the grasp it
starts from) charged extra time; then it runs the policy of each turn's axis
until the turn is made. What tells it a turn is made is its `sensing`:

- 'object': the object's orientation, as a camera would give it (the task's
  `object_orientation` observable). Each step's turn about the axis is
  summed; after each turn it plans again from where the object is, so that
  the next turns correct what a policy turned off its axis.
- 'hand': only what the hand senses. Each turn lasts its angle over its
  policy's rate (dead reckoning), and the plan is never revised; the
  orientation is read once, at the start, as the command "turn by this much".

Plans stop short of the target by up to half the task's tolerance. With
consecutive goals, a new target plans again from where the object is (with
the hand's sensing, that reading is the new command). A switch of
axis waits, with the acting policy going on, until four fingertips hold, for a
second at most; then, for its first 0.2 s, the new policy's action is blended
with the old one's. With the object's pose it also sees a turn stall (the
policy holds a grasp it cannot turn from) and has the other axis's policy turn
1 rad to regrasp before it plans again, for a stalled turn about each of
`regrasp_axes`. Given a `Lift`, before a switch it first carries an object
that has sunk in the grasp back up to the grasp centre's height.
`with_mirrors` adds each policy's mirror image (`dmgait.mirror`), which turns
about the opposite axis, so that every turn can go the shorter way round.

Which runs an object's re-orientation uses, and how, is data:
`runs/reorient/<object>/pair.json` (`pair`).
"""

import json
import pathlib

from acme import core
import numpy as np

from dmgait import grasp
from dmgait import inverse_kinematics
from dmgait import mirror
from dmgait import reorientation
from dmgait import task as task_module

SENSING = ('object', 'hand')
# A switch of axis waits until this many fingertips sense a contact...
_FIRM_CONTACTS = 4
# ...or this many control steps (1 s) have passed.
_MAX_WAIT_STEPS = 20
# With the object's pose, a turn that gains less than this (rad) in this many
# control steps (2 s) has stalled...
_STALL_RAD = 0.2
STALL_STEPS = 40
# ...so the other axis's policy turns this far (rad), which regrasps.
NUDGE_RAD = 1.0
# The axes whose stalled turns are regrasped, where a pair does not say.
REGRASP_AXES = ('z', 'x')
# For this many control steps after a take-over the action blends both policies'.
BLEND_STEPS = 4
# An episode's first plan starts with a turn about z (the axis of its SGS
# grasp) unless that takes this much longer (s).
FIRST_AXIS, FIRST_CHARGE = 'z', 6.0
# Before a switch of axis, an object whose centre has sunk this far (m) below
# the grasp centre is lifted back to the grasp centre's height, for this many
# control steps (1 s) at most.
SUNK = 0.005
MAX_LIFT_STEPS = 20
# The axes the policies turn about, in the hand frame.
AXES = {'x': np.array([1.0, 0.0, 0.0]), 'z': np.array([0.0, 0.0, 1.0]),
        '-x': np.array([-1.0, 0.0, 0.0]), '-z': np.array([0.0, 0.0, -1.0])}
# What a pair.json holds beside its runs, and the values where it is silent.
PAIR_OPTIONS = dict(mirrored=False, lift=False, regrasp_axes=REGRASP_AXES)


def pair(shape, root='.'):
  """How `shape` is re-oriented, from `root`/runs/reorient/<shape>/pair.json.

  Returns {'z': run, 'x': run, 'mirrored', 'lift', 'regrasp_axes'}, runs as
  paths from `root`.

  Raises:
    ValueError: if the file is missing or names anything else.
  """
  path = pathlib.Path(root) / 'runs' / 'reorient' / shape / 'pair.json'
  try:
    given = json.loads(path.read_text())
  except (OSError, ValueError) as e:
    raise ValueError(f'{path}: not a re-orientation pair ({e})') from None
  unknown = set(given) - {'z', 'x', *PAIR_OPTIONS}
  if unknown or not {'z', 'x'} <= set(given):
    raise ValueError(f'{path} must name runs z and x and may set {", ".join(PAIR_OPTIONS)}; '
                     f'got {sorted(given)}')
  chosen = dict(PAIR_OPTIONS, **given)
  chosen['regrasp_axes'] = tuple(chosen['regrasp_axes'])
  return chosen


class Mirrored(core.Actor):
  """An axis policy seen in the hand's mirror: it turns about the opposite axis.

  (`dmgait.mirror`: the +z gait turns about -z, the +x pivot about -x.)
  """

  def __init__(self, policy):
    self._policy = policy

  def select_action(self, observation):
    return mirror.joints(self._policy.select_action(mirror.observation(observation)))

  def observe_first(self, timestep):
    self._policy.observe_first(timestep._replace(observation=mirror.observation(
        timestep.observation)))

  def observe(self, action, next_timestep):
    self._policy.observe(mirror.joints(action), next_timestep._replace(
        observation=mirror.observation(next_timestep.observation)))

  def update(self, wait=False):
    self._policy.update(wait)


def with_mirrors(policies, rates):
  """`policies` and `rates` with each axis's mirror image added, about the opposite axis."""
  policies, rates = dict(policies), dict(rates)
  for axis in [a for a in policies if not a.startswith('-')]:
    policies['-' + axis], rates['-' + axis] = Mirrored(policies[axis]), rates[axis]
  return policies, rates


class Lift:
  """Set-points that carry a held object up: each touching fingertip rises and presses in.

  From what a camera and the hand give: the object's position, the joint
  angles and which fingertips touch. Each control step moves every touching
  fingertip's centre `rise` (m) up and `press` (m) towards the object's axis
  through its centre, by one damped least-squares step of its finger's
  kinematics; friction takes the object along.
  """

  def __init__(self, physics, hand, action_scale, rise=0.002, press=0.0005):
    self._kinematics = inverse_kinematics.FingertipIK(physics, hand, damping=1e-6)
    self._action_scale, self._rise, self._press = float(action_scale), rise, press

  def action(self, observation):
    q = np.asarray(observation['hand/joint_positions'], float)
    touching = np.asarray(observation['hand/fingertip_contact_forces'], float) > 0
    inward = np.asarray(observation['object_position'], float) - self._kinematics.fingertips(q)
    inward[:, 2] = 0.0
    inward /= np.maximum(np.linalg.norm(inward, axis=1, keepdims=True), 1e-9)
    displacements = self._press * inward
    displacements[:, 2] = self._rise
    displacements[~touching] = 0.0
    return np.clip(self._kinematics.displace(q, displacements) / self._action_scale, -1.0, 1.0)


def _matrix(observation, key):
  return np.asarray(observation[key], float).reshape(3, 3)


class Sequencer(core.Actor):
  """Runs axis policies, one turn after another, towards the task's target."""

  def __init__(self, policies, rates, sensing='object', lift=None, regrasp_axes=REGRASP_AXES,
               tolerance=reorientation.TOLERANCE, consecutive=False):
    """Builds the sequencer.

    Args:
      policies: the axis policies, `core.Actor`s by axis name ('z', 'x').
      rates: each policy's measured turning rate (rad/s), by axis name.
      sensing: one of `SENSING`.
      lift: a `Lift` to carry a sunk object back up before each switch of
        axis; None switches as it finds the grasp. It reads the object's
        position, so it needs sensing 'object'.
      regrasp_axes: the axes, of 'z' and 'x', whose stalled turns (either way
        round) are handed to the other axis to regrasp; a stalled turn about
        another goes on.
      tolerance: the task's (rad); a plan stops short of the target by up to
        half of it.
      consecutive: whether the task draws a new target after each success,
        which the sequencer then plans for.
    """
    if sensing not in SENSING:
      raise ValueError(f'Unknown sensing {sensing!r}; allowed: {", ".join(SENSING)}.')
    if lift is not None and sensing != 'object':
      raise ValueError("a lift reads the object's position: it needs sensing 'object', "
                       f'not {sensing!r}')
    if 'z' not in policies:
      raise ValueError('the sequencer needs the z-axis gait policy: episodes start from grasps '
                       'about z')
    if not set(regrasp_axes) <= {'z', 'x'}:
      raise ValueError(f'regrasp_axes are of z and x, got {list(regrasp_axes)}')
    if set(rates) != set(policies) or min(rates.values()) <= 0:
      raise ValueError(f'every policy needs a positive rate; policies {sorted(policies)}, '
                       f'rates {rates}')
    self._policies = policies
    self._rates = rates
    self._sensing = sensing
    self._lift = lift
    self._regrasp_axes = tuple(regrasp_axes)
    self._plan_tolerance = tolerance / 2
    self._consecutive = consecutive
    self.turns = []  # The plan's turns still to make, the current one first.
    self.planned_turns = []  # The first plan, whole.
    self.axis = None  # The axis of the policy that acted last.
    self._handed_over = None  # The axis before the last take-over, while they blend.
    self.waits = 0  # Steps in which a switch of axis waited for a firm grasp.
    self.turns_made = 0
    self.stalls = 0  # Stalled turns, each handed to the other axis for a regrasp.
    self.lifts = 0  # Steps that lifted a sunk object before a switch.

  @property
  def predicted_seconds(self):
    """The first plan's duration at the policies' rates."""
    return sum(angle / self._rates[axis] for axis, angle in self.planned_turns)

  def _plan(self, orientation, target, replan=False):
    rotation = target @ orientation.T
    turns = reorientation.plan(rotation, self._rates, self._plan_tolerance, FIRST_AXIS,
                               0.0 if replan else FIRST_CHARGE)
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
    self.waits = 0
    self.turns_made = 0
    self.stalls = 0
    self.lifts = 0
    self._progress = None
    self._waited = self._lifted = 0
    self._handed_over, self._blended = None, 0

  def select_action(self, observation):
    if not self.turns:  # Nothing left to turn (sensing 'hand'): hold the set-points.
      self.axis = None
      return np.zeros(len(observation['hand/joint_setpoints']))
    contacts = int(np.count_nonzero(np.asarray(observation['hand/fingertip_contact_forces'])))
    switching = self.axis is not None and self.axis != self.turns[0][0]
    if switching and self._lifting(observation):
      return self._lift.action(observation)
    if switching and contacts < _FIRM_CONTACTS and self._waited < _MAX_WAIT_STEPS:
      self._waited += 1
      self.waits += 1
    else:
      self._waited = 0
      if switching:
        self._handed_over, self._blended, self._lifted = self.axis, 0, 0
      self.axis = self.turns[0][0]
    action = self._policies[self.axis].select_action(observation)
    if self._handed_over is not None and self._blended < BLEND_STEPS:
      self._blended += 1
      share = self._blended / (BLEND_STEPS + 1)  # The new policy's.
      action = (share * action
                + (1.0 - share) * self._policies[self._handed_over].select_action(observation))
    return action

  def _lifting(self, observation):
    """Whether this step of a pending switch lifts the object (counted once a switch)."""
    if self._lift is None or self._lifted >= MAX_LIFT_STEPS:
      return False
    sunk = grasp.GRASP_CENTRE[2] - float(np.asarray(observation['object_position'])[2])
    if sunk > (0.0 if self._lifted else SUNK):  # Once begun, up to the grasp centre.
      self._lifted += 1
      self.lifts += 1
      return True
    self._lifted = MAX_LIFT_STEPS  # Lifted, or never sunk: this switch goes on.
    return False

  def observe(self, action, next_timestep):
    del action  # Unused.
    target = _matrix(next_timestep.observation, 'target_orientation')
    if self._consecutive and not np.array_equal(target, self._target):  # The next goal.
      self._target, self._progress = target, None
      self._orientation = _matrix(next_timestep.observation, 'object_orientation')
      self._plan(self._orientation, target, replan=True)
      return
    if self._sensing == 'hand':
      if self.turns and self.axis == self.turns[0][0]:
        self._turned(self._rates[self.axis] * task_module.CONTROL_TIMESTEP)
      return
    orientation = _matrix(next_timestep.observation, 'object_orientation')
    if self.turns and self.axis == self.turns[0][0]:
      step = reorientation.rotation_vector(orientation @ self._orientation.T)
      if self._turned(float(step @ AXES[self.axis])):
        self._plan(orientation, self._target, replan=True)
      elif self.axis.lstrip('-') in self._regrasp_axes and self._stalled():
        # A policy about the other axis, either way round, regrasps.
        other = next((axis for axis in self._policies
                      if axis.lstrip('-') != self.axis.lstrip('-')), None)
        if other is not None:
          self.turns.insert(0, [other, NUDGE_RAD])
          self._progress = None
          self.stalls += 1
    elif not self.turns:  # Within the plan's tolerance, but not yet the task's success.
      self._plan(orientation, self._target, replan=True)
    self._orientation = orientation

  def _turned(self, angle):
    """Counts `angle` of the turn in progress; whether that made it."""
    self.turns[0][1] -= angle
    if self.turns[0][1] > 0:
      return False
    self.turns.pop(0)
    self.turns_made += 1
    self._progress = None
    return True

  def _stalled(self):
    """Whether the turn in progress gained under _STALL_RAD in the last STALL_STEPS."""
    steps, left = self._progress or (0, self.turns[0][1])
    steps += 1
    if steps < STALL_STEPS:
      self._progress = steps, left
      return False
    self._progress = 0, self.turns[0][1]
    return left - self.turns[0][1] < _STALL_RAD

  def update(self, wait=False):
    del wait  # The axis policies are fixed.
