"""Physical episode metrics: radians turned about the axis, drops, contacts.

A `dm_env` wrapper around a dmgait environment that sums the object's turn
about the task axis over each episode and notes whether and when the object
was dropped and how many fingertips held it at each step.

The turn of a control step is read from the object's orientations at its start
and end, not from w sampled once in it: a set-point step moves the fingers,
and the object with them, mostly early in the step, so w at its end
under-counts the turn.

The turn is also summed over the steps that end with the object held by three
or more fingertips and nothing else, the reward's own condition: an object
rolled on the finger links, or pushed while one fingertip touches it, turns
without being finger-gaited, and only the first sum counts it.

Regrasps tell a gait from in-grasp motion, whatever the axis: a fingertip that
leaves the object and touches it again at another place on it. An in-grasp
twist turns the object as far as the fingers reach without one.
"""

import mujoco
import numpy as np

from dmgait import geometry
from dmgait import wrappers

# How often (s) the radians turned so far are noted: when in an episode the
# object turns (early in-grasp twists, or steadily, gait after gait).
MARK_SECONDS = 5.0

# A regrasp: a fingertip off the object for at least REGRASP_OFF_SECONDS (not
# the chatter of a contact flickering for a step) that touches it again at least
# REGRASP_DISTANCE (m) from where it left, in the object's frame (not a finger
# lifted and put back on the same spot).
REGRASP_OFF_SECONDS = 0.1
REGRASP_DISTANCE = 0.01


class PhysicalMetrics(wrappers.EnvironmentWrapper):
  """Passes timesteps through and keeps the current episode's physical metrics."""

  def __init__(self, environment):
    super().__init__(environment)
    self._num_tips = len(environment.task.hand.fingertips)
    self._mark_steps = round(MARK_SECONDS / environment.control_timestep())
    self._off_steps = round(REGRASP_OFF_SECONDS / environment.control_timestep())
    self._start()

  def _start(self):
    self.rotation = 0.0  # Radians turned about the axis k so far.
    self.rotation_fingertips = 0.0  # ... in steps that end held by fingertips only.
    self.rotation_marks = []  # `rotation` at every MARK_SECONDS of the episode.
    self.held_spin = []  # w.k at each step with >= 3 fingertips on the object.
    self.dropped = False
    self.time_to_drop = None  # Seconds, when dropped.
    self.diverged = False  # The physics diverged, which ended the episode.
    self.contacts = [0] * (self._num_tips + 1)  # Steps with n_c = 0..5.
    self.regrasps = [0] * self._num_tips  # Per fingertip.
    self.steps = 0

  def _begin_episode(self):
    """Notes where the object starts, once the episode's physics exists."""
    self._start()
    task, physics = self._environment.task, self._environment.physics
    palm = physics.bind(task.hand.palm_frame).xmat.reshape(3, 3)
    self._world_axis = (palm @ task.axis).tolist()  # The hand is fixed to the world.
    self._axis = task.axis.tolist()
    start = task.object.qpos_address  # The free joint: position, then quaternion.
    self._position = slice(start, start + 3)
    self._quaternion = slice(start + 3, start + 7)
    # Python floats and lists: the metrics run at every control step.
    self._qpos = physics.data.qpos
    self._orientation = self._qpos[self._quaternion].tolist()
    self._tips = physics.bind(task.hand.fingertips)
    self._touching = task.grasp_state.fingertips_touching.tolist()
    self._left_at = [None] * self._num_tips  # (step, object-frame point) of a leave.

  def _tips_in_object_frame(self):
    physics = self._environment.physics
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, physics.data.qpos[self._quaternion])
    offsets = self._tips.xpos - physics.data.qpos[self._position]
    return offsets @ rotation.reshape(3, 3)  # Rows: R.T @ offset.

  def _count_regrasps(self, touching):
    if touching == self._touching:
      return
    changed = [tip for tip, (now, before) in enumerate(zip(touching, self._touching))
               if now != before]
    self._touching = touching
    points = self._tips_in_object_frame()
    for tip in changed:
      if not touching[tip]:
        self._left_at[tip] = (self.steps, points[tip])
      elif self._left_at[tip] is not None:
        step, point = self._left_at[tip]
        if (self.steps - step >= self._off_steps and
            np.linalg.norm(points[tip] - point) >= REGRASP_DISTANCE):
          self.regrasps[tip] += 1

  def _turn(self):
    """Radians the object turned about k in the control step just taken."""
    previous = self._orientation
    self._orientation = self._qpos[self._quaternion].tolist()
    return geometry.turn_about(self._world_axis, previous, self._orientation)

  def reset(self):
    timestep = self._environment.reset()
    self._begin_episode()
    return timestep

  def step(self, action):
    timestep = self._environment.step(action)
    if timestep.first():  # The environment restarted itself after a LAST.
      self._begin_episode()
      return timestep
    if self._environment.physics_diverged:
      # MuJoCo reset the state: the step says nothing about the turn or the grasp.
      self.diverged = True
      return timestep
    state = self._environment.task.grasp_state
    turn = self._turn()
    self.rotation += turn
    if state.held_by_fingertips:
      self.rotation_fingertips += turn
    self.steps += 1
    if self.steps % self._mark_steps == 0:
      self.rotation_marks.append(self.rotation)
    self.contacts[state.num_contacts] += 1
    self._count_regrasps(state.fingertips_touching.tolist())
    if state.num_contacts >= 3:
      wx, wy, wz = state.angular_velocity.tolist()
      kx, ky, kz = self._axis
      self.held_spin.append(wx * kx + wy * ky + wz * kz)
    if state.dropped and not self.dropped:
      self.dropped = True
      self.time_to_drop = self._environment.physics.time()
    return timestep

  def summary(self):
    """The finished episode's metrics as a flat dict."""
    return dict(
        rotation_rad=self.rotation,
        rotation_marks=list(self.rotation_marks),
        rotation_fingertips_rad=self.rotation_fingertips,
        angvel_held=float(np.mean(self.held_spin)) if self.held_spin else 0.0,
        dropped=self.dropped,
        time_to_drop_s=self.time_to_drop,
        diverged=self.diverged,
        steps=self.steps,
        contacts=np.array(self.contacts),
        regrasps=sum(self.regrasps),
        regrasps_per_fingertip=list(self.regrasps))
