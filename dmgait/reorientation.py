"""Re-orientation: turn the object to a target orientation in the hand frame.

The paper learns one policy per axis of the hand and proposes to reach any
orientation by running them in sequence; this task is what such a sequence is
measured on. Each episode draws a target orientation of the object relative
to the hand. The episode succeeds, and ends, when the object is within
`TOLERANCE` of it (or the task's tolerance; settled, where asked) while three
or more fingertips and nothing else hold it; it fails when the object is
dropped or after `TIME_LIMIT`. With consecutive goals each success draws the
next target and the episode counts them.

Reward per control step: 1 on success, else 0. The orientation error, the
target and the object's orientation are task observables, for a sequencer
that reads the object's pose (as a camera would give it) and for logging; the hand's observables, which the
axis policies read, are those of the gaiting tasks.
"""

import itertools
import math

from dm_control.composer.observation import observable
import numpy as np

from dmgait import geometry
from dmgait import task as task_module

# MuJoCo Playground's LeapCubeReorient counts a target reached within 0.4 rad.
TOLERANCE = 0.4
# Time for several turns at the axis policies' rates (about 1 rad/s about z).
TIME_LIMIT = 60.0
# Consecutive goals, as Dactyl counts them: each goal must be reached within
# this (s), and an episode counts at most this many.
GOAL_TIME_LIMIT = 30.0
MAX_SUCCESSES = 50
# Target distributions: uniform over rotations; uniform over those at least
# 90 degrees from the start; a turn about the hand's z axis alone (what one
# finger-gaiting policy reaches, the sequence's yardstick).
TARGETS = ('uniform', 'far', 'z')
FAR_ANGLE = math.pi / 2
# What the task observes besides the hand: the goal, and the object's pose
# (in the hand frame: 3x3 matrices flattened, and the centre's position) as a
# camera would give it.
GOAL_OBSERVABLES = ('target_orientation', 'orientation_error', 'object_orientation',
                    'object_position')


def rotation_vector(rotation):
  """The axis times the angle (rad) of a rotation matrix (its angle below pi)."""
  m = rotation
  vector = 0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
  sine = float(np.linalg.norm(vector))
  angle = rotation_angle(rotation)
  return vector * (angle / sine) if sine > 1e-12 else vector


def rotation_angle(rotation):
  """The angle (rad, 0 to pi) of a rotation matrix."""
  return math.acos(min(1.0, max(-1.0, (float(np.trace(rotation)) - 1.0) / 2.0)))


class Reorient(task_module.Gait):
  """Bring the object to an orientation drawn each episode, held by fingertips only."""

  def __init__(self, hand, obj, initializer, targets='uniform', tolerance=TOLERANCE,
               settled_speed=None, consecutive=False, **gait_options):
    """Builds the task.

    Args:
      hand: a `dmgait.hand.Hand`.
      obj: a `dmgait.objects.Object`.
      initializer: places hand and object (grasps about the hand's z axis).
      targets: one of `TARGETS` (`dmgait.suite.hand.TaskOptions` checks it).
      tolerance: a target is reached within this angle (rad).
      settled_speed: a target is reached only with the object turning slower
        than this (rad/s), as Visual Dexterity counts it; None for any speed.
      consecutive: after each success a new target, from where the object is
        (as Dactyl counts); the episode ends at a drop, a goal not reached in
        `GOAL_TIME_LIMIT`, or `MAX_SUCCESSES`.
      **gait_options: the options of `task.Gait` but the axis (observations,
        noise, perturbations, physics); its axis is z, the grasps' axis.
    """
    super().__init__(hand, obj, (0.0, 0.0, 1.0), initializer, **gait_options)
    self._targets = targets
    self._tolerance = float(tolerance)
    self._settled_speed = settled_speed
    self._consecutive = bool(consecutive)
    self.goal_seconds = []  # Each reached goal's time from its start (s).
    self._target = np.eye(3)
    self._error = 0.0
    self._succeeded = False
    self._task_observables['target_orientation'] = observable.Generic(
        lambda _: self._target.ravel().copy())
    self._task_observables['orientation_error'] = observable.Generic(
        lambda _: np.float64(self._error))
    self._task_observables['object_orientation'] = observable.Generic(
        lambda physics: self.object_orientation(physics).ravel())
    self._task_observables['object_position'] = observable.Generic(self.object_position)
    for name in GOAL_OBSERVABLES:
      self._task_observables[name].enabled = True

  @property
  def target(self):
    """The target orientation of the object in the hand frame (a rotation matrix)."""
    return self._target

  @property
  def succeeded(self):
    """This step reached the target: within the tolerance, held by fingertips only (and settled)."""
    return self._succeeded

  @property
  def successes(self):
    """The targets reached this episode."""
    return len(self.goal_seconds)

  def set_target(self, physics, rotation):
    """Replaces this episode's target (a rotation matrix in the hand frame)."""
    rotation = np.asarray(rotation, float)
    if rotation.shape != (3, 3) or not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-6):
      raise ValueError(f'target must be a 3x3 rotation matrix, got {rotation.tolist()}.')
    self._target = rotation.copy()
    self._update_goal(physics)

  def object_orientation(self, physics):
    """The object's orientation in the hand frame (a rotation matrix)."""
    palm = physics.bind(self._hand.palm_frame).xmat.reshape(3, 3)
    return palm.T @ physics.data.xmat[self._object.body_id].reshape(3, 3)

  def object_position(self, physics):
    """The object's centre in the hand frame (m)."""
    palm = physics.bind(self._hand.palm_frame)
    return palm.xmat.reshape(3, 3).T @ (physics.data.xpos[self._object.body_id] - palm.xpos)

  def orientation_error(self, physics):
    """The angle (rad) of the turn from the object's orientation to the target."""
    return rotation_angle(self._target @ self.object_orientation(physics).T)

  def initialize_episode(self, physics, random_state):
    super().initialize_episode(physics, random_state)
    self.goal_seconds, self._goal_start = [], 0.0
    self._draw_target(physics, random_state)
    self._update_goal(physics)

  def _draw_target(self, physics, random_state):
    start = self.object_orientation(physics)
    if self._targets == 'z':
      self._target = turn_matrix('z', random_state.uniform(-math.pi, math.pi)) @ start
    else:
      while True:  # Rejection: a far target is found in about 1.5 draws.
        self._target = geometry.random_rotation(random_state)
        if (self._targets == 'uniform'
            or rotation_angle(self._target @ start.T) >= FAR_ANGLE):
          break

  def after_step(self, physics, random_state):
    super().after_step(physics, random_state)
    self._update_goal(physics)
    if self._succeeded:
      now = float(physics.time())
      self.goal_seconds.append(now - self._goal_start)
      if self._consecutive and self.successes < MAX_SUCCESSES:
        self._goal_start = now
        self._draw_target(physics, random_state)
        self._error = self.orientation_error(physics)  # The new goal's, observed next.

  def _update_goal(self, physics):
    self._error = self.orientation_error(physics)
    self._succeeded = self._error <= self._tolerance and self._state.held_by_fingertips
    if self._succeeded and self._settled_speed is not None:
      self._succeeded = float(np.linalg.norm(self._state.angular_velocity)) < self._settled_speed

  def get_reward(self, physics):
    return 1.0 if self._succeeded else 0.0

  def _timed_out(self, physics):
    return self._consecutive and physics.time() - self._goal_start >= GOAL_TIME_LIMIT

  def should_terminate_episode(self, physics):
    if self._consecutive:
      return (self._state.dropped or self.successes >= MAX_SUCCESSES
              or self._timed_out(physics))
    return self._state.dropped or self._succeeded

  def get_discount(self, physics):
    finished = self._succeeded and (not self._consecutive or self.successes >= MAX_SUCCESSES)
    return 0.0 if self._state.dropped or finished else 1.0


# Turns shorter than this (rad) are left out of a plan.
_NEGLIGIBLE_TURN = 1e-3
# Swaps the hand's x and z axes (a proper rotation: y flips), so that x-z-x
# angles are the z-x-z angles of the conjugated rotation.
_SWAP_X_Z = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


def _zxz(rotation):
  """Both solutions (a, b, c) of rotation = Rz(c) Rx(b) Rz(a): a first, about fixed axes."""
  m = rotation
  b = math.acos(min(1.0, max(-1.0, m[2, 2])))
  if math.sin(b) > 1e-6:
    a, c = math.atan2(m[2, 0], m[2, 1]), math.atan2(m[0, 2], -m[1, 2])
    return [(a, b, c), (a + math.pi, -b, c + math.pi)]
  if m[2, 2] > 0:  # A turn about z alone.
    return [(math.atan2(m[1, 0], m[0, 0]), 0.0, 0.0)]
  return [(0.0, math.pi, math.atan2(m[1, 0], m[0, 0]))]  # Half a turn about x, then z.


def _turns(angles, axes):
  """Positive turns (axis, rad) of Euler angles, negligible ones left out, neighbours merged."""
  turns = [(axis, angle % (2 * math.pi)) for angle, axis in zip(angles, axes)]
  return _merged([(axis, angle) for axis, angle in turns
                  if _NEGLIGIBLE_TURN < angle < 2 * math.pi - _NEGLIGIBLE_TURN])


def _merged(turns):
  """`turns` with neighbours about one axis made one turn, and negligible ones left out."""
  merged = []
  for axis, angle in turns:
    if merged and merged[-1][0] == axis:
      merged[-1] = (axis, (merged[-1][1] + angle) % (2 * math.pi))
    else:
      merged.append((axis, angle))
  return [t for t in merged if _NEGLIGIBLE_TURN < t[1] < 2 * math.pi - _NEGLIGIBLE_TURN]


def plan(rotation, rates, tolerance=0.0, first=None, charge=0.0):
  """The quickest turns about the hand's axes whose sequence makes `rotation`.

  An axis policy turns its object one way, so every turn is positive: a turn
  of -1 rad about z is one of 2 pi - 1 about z, or of 1 about -z where a
  policy turns about -z (`dmgait.mirror`). The candidates are the z-x-z and
  x-z-x Euler angles of `rotation`, both solutions of each, and each of them
  with turns left out where the rest still comes within `tolerance`: a target
  that is near enough is not worth a turn of almost 2 pi. Each turn goes the
  quicker way round, and the quickest plan at `rates` wins.

  Args:
    rotation: the turn to make, a rotation matrix in the hand frame.
    rates: rad/s of the available policies by axis name: 'z' and/or 'x', and
      optionally '-z' and '-x'.
    tolerance: how far (rad) the turns may leave the object from `rotation`.
    first: the axis ('z' or 'x', either way round) a plan should start about,
      such as that of the grasp it starts from.
    charge: the seconds a plan that starts about another axis than `first`
      counts beyond its turns' time.

  Returns:
    [(axis name, radians)] in the order to make them (the first turn acts
    first, each about the hand's fixed axis), or None where the available
    axes cannot make `rotation`. Within `tolerance` of `rotation`, [].
  """
  rotation = np.asarray(rotation, float)
  exact = [_turns(a, 'zxz') for a in _zxz(rotation)]
  exact += [_turns(a, 'xzx') for a in _zxz(_SWAP_X_Z @ rotation @ _SWAP_X_Z.T)]
  candidates = []
  for turns in exact:
    for kept in itertools.product((True, False), repeat=len(turns)):
      some = [turn for turn, keep in zip(turns, kept) if keep]
      if all(kept) or rotation_angle(rotation @ compose(some).T) <= tolerance:
        candidates.append(_merged(some))
  usable = [turns for turns in (_quicker_ways(c, rates) for c in candidates)
            if turns is not None]
  if not usable:
    return None

  def seconds(turns):
    elsewhere = bool(turns) and turns[0][0].lstrip('-') != first
    return sum(angle / rates[axis] for axis, angle in turns) + charge * elsewhere

  return min(usable, key=seconds)


def _quicker_ways(turns, rates):
  """Each of `turns` the quicker way round at `rates`; None if an axis has no policy."""
  quicker = []
  for axis, angle in turns:
    ways = [(name, turn) for name, turn in ((axis, angle), ('-' + axis, 2 * math.pi - angle))
            if name in rates]
    if not ways:
      return None
    quicker.append(min(ways, key=lambda way: way[1] / rates[way[0]]))
  return quicker


def compose(turns):
  """The rotation matrix of `turns`, [(axis name, radians)], made in order about the fixed axes."""
  rotation = np.eye(3)
  for axis, angle in turns:
    rotation = turn_matrix(axis, angle) @ rotation
  return rotation


def turn_matrix(axis, angle):
  """The rotation matrix of a turn by `angle` about the hand's `axis` ('x', 'y', 'z', '-x', ...)."""
  if axis.startswith('-'):
    axis, angle = axis[1:], -angle
  c, s = math.cos(angle), math.sin(angle)
  i, j = {'x': (1, 2), 'y': (2, 0), 'z': (0, 1)}[axis]
  matrix = np.eye(3)
  matrix[i, i], matrix[i, j], matrix[j, i], matrix[j, j] = c, -s, s, c
  return matrix
