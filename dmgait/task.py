"""The finger-gaiting task: turn the object about an axis of the hand (paper eq. 2).

Reward per control step, with r_max = phi_max = 0.5:

    r = min(r_max, w.k) * I[n_c >= 3 and phi <= phi_max and fingertips only]
      + min(0, w.k)     * otherwise

where w is the object's angular velocity in the hand frame, k the unit axis,
phi the angle between w and k, and n_c the number of fingertips touching the
object; "fingertips only" means no other part of the hand touches it.

The episode ends with discount 0 when the object is dropped: it touches the palm
or the table, or its centre strays out of the fingers' reach (`dmgait.grasp`).
"""

import dataclasses
import math

from dm_control import composer
from dm_control.composer.observation import observable
from dm_env import specs
import numpy as np

from dmgait import arena as arena_module
from dmgait import grasp
from dmgait import hand_orientation as hand_orientation_module
from dmgait import randomization as randomization_module

R_MAX = 0.5
PHI_MAX = 0.5

# Control at 20 Hz, as Hora and MuJoCo Playground's LEAP tasks. 30 s episodes
# (600 steps) leave room for several finger gaits; every task uses the same
# numbers so returns compare across objects and axes.
CONTROL_TIMESTEP = 0.05
TIME_LIMIT = 30.0

# Largest set-point change per control step (rad): 1 rad/s at 20 Hz.
ACTION_SCALE = 0.05

# Names of the policy's observation components: the paper's eq. 1, and the
# direction of gravity in the hand frame (as a wrist IMU gives it).
OBSERVATION_COMPONENTS = {
    'q': 'joint_positions',
    'q_d': 'joint_setpoints',
    'c': 'fingertip_contact_positions',
    't_n': 'fingertip_contact_forces',
    'n_hat': 'fingertip_contact_normals',
    'g': 'gravity',
}
# The paper's: what a policy observes unless told otherwise.
DEFAULT_OBSERVATIONS = ('q', 'q_d', 'c', 't_n', 'n_hat')


@dataclasses.dataclass(frozen=True)
class PhysicsOptions:
  """The MuJoCo step and solver settings of a task (MJCF's `<option>`).

  The field defaults are MuJoCo's own; `PHYSICS` is what every task uses.

  Attributes:
    timestep: the physics step (s); it must divide the 50 ms control step.
    iterations: the constraint solver's most iterations per step.
    ls_iterations: its most line-search iterations per iteration.
    noslip_iterations: iterations of the no-slip post-pass; 0 turns it off.
    impratio: frictional to normal impedance of elliptic cones.
    cone: the friction cone, 'elliptic' or 'pyramidal'.
  """
  timestep: float = 0.002
  iterations: int = 100
  ls_iterations: int = 50
  noslip_iterations: int = 0
  impratio: float = 10.0
  cone: str = 'elliptic'

  def __post_init__(self):
    substeps = CONTROL_TIMESTEP / self.timestep if self.timestep > 0 else 0
    if not (math.isfinite(substeps) and substeps >= 1
            and abs(substeps - round(substeps)) < 1e-6):
      raise ValueError(f'physics timestep must divide the control step '
                       f'({CONTROL_TIMESTEP} s), got {self.timestep}.')
    if self.iterations < 1 or self.ls_iterations < 1 or self.noslip_iterations < 0:
      raise ValueError(f'iterations and ls_iterations must be >= 1 and noslip_iterations '
                       f'>= 0, got {self.iterations}, {self.ls_iterations}, '
                       f'{self.noslip_iterations}.')
    if not self.impratio >= 1:
      raise ValueError(f'impratio must be >= 1, got {self.impratio}.')
    if self.cone not in ('elliptic', 'pyramidal'):
      raise ValueError(f"cone must be 'elliptic' or 'pyramidal', got {self.cone!r}.")

  @classmethod
  def of(cls, options):
    """`options` as PhysicsOptions: None (the default), a dict of fields, or one."""
    if options is None or isinstance(options, cls):
      return options or PHYSICS
    unknown = set(options) - {f.name for f in dataclasses.fields(cls)}
    if unknown:
      raise ValueError(f'Unknown physics options {sorted(unknown)}; allowed: '
                       f'{", ".join(f.name for f in dataclasses.fields(cls))}.')
    return dataclasses.replace(PHYSICS, **options)


def parse_physics(text):
  """`timestep=0.01,cone=pyramidal` as the dict of `PhysicsOptions` fields it names.

  Raises:
    ValueError: for a malformed pair, an unknown field or a bad value.
  """
  types = {f.name: f.type for f in dataclasses.fields(PhysicsOptions)}
  options = {}
  for item in filter(None, text.split(',')):
    key, sep, value = item.partition('=')
    if not sep:
      raise ValueError(f'physics settings are key=value pairs, got {item!r} in {text!r}.')
    try:
      options[key] = types.get(key, str)(value)
    except ValueError:
      raise ValueError(f'physics option {key} takes a number, got {value!r}.') from None
  PhysicsOptions.of(options)  # Checks the names and the values.
  return options


# Every task's physics: 10 ms steps, 5 to a control step, as MuJoCo Playground's
# LEAP tasks, and MuJoCo's solver otherwise (`agents/physics_study.py` compares
# the settings).
PHYSICS = PhysicsOptions(timestep=0.01)


def unit_axis(axis):
  """`axis` scaled to unit length; ValueError unless a finite non-zero 3-vector."""
  axis = np.asarray(axis, float)
  if axis.shape != (3,) or not np.isfinite(axis).all() or not np.linalg.norm(axis):
    raise ValueError(f'axis must be a non-zero 3-vector, got {axis!r}.')
  return axis / np.linalg.norm(axis)


class Gait(composer.Task):
  """Turn an object about a fixed unit axis of the hand, fingertips only."""

  def __init__(self, hand, obj, axis, initializer,
               observations=DEFAULT_OBSERVATIONS,
               action_scale=ACTION_SCALE, perturbation_force=0.0,
               perturbation_rate=10.0, drop_penalty=0.0, sink_cost=0.0, log_observables=False,
               physics=None, hand_orientation='up', randomization=None):
    """Builds the task; `dmgait.suite.hand.TaskOptions` checks the options.

    Args:
      hand: a `dmgait.hand.Hand`.
      obj: a `dmgait.objects.Object`.
      axis: the desired rotation axis k in the hand frame; normalised here.
      initializer: a `composer.Initializer` that places hand and object.
      observations: which of q, q_d, c, t_n, n_hat and g the policy observes.
      action_scale: set-point change (rad) per control step at action 1.
      perturbation_force: magnitude (N) of a random force on the object's
        centre, redrawn `perturbation_rate` times a second; 0 for none.
      perturbation_rate: how often (Hz) the perturbation force is redrawn.
      drop_penalty: subtracted from the reward of the step that drops the
        object; 0 is the paper's eq. 2.
      sink_cost: reward lost per control step per metre the object's centre is
        below the grasp centre; 0 is eq. 2.
      log_observables: also put the reward's inputs and the object's state in
        every observation, for logging (the policy must not read them).
      physics: `PhysicsOptions`, or a dict of some of their fields; None for
        `PHYSICS`.
      hand_orientation: how the hand is mounted (`dmgait.hand_orientation`):
        'up', 'sideways', 'down', 'random' (drawn each episode) or a rotation
        matrix. Turned, the hand holds the object over no table.
      randomization: the physics drawn each episode (`dmgait.randomization`):
        None, 'train', 'held_out', or {parameter: [low, high]}.
    """
    self._axis = unit_axis(axis)
    self._axis_components = tuple(self._axis.tolist())
    self._hand = hand
    self._object = obj
    self._initializer = initializer
    self._action_scale = float(action_scale)
    self._drop_penalty = float(drop_penalty)
    self._sink_cost = float(sink_cost)
    self._perturbation_force = float(perturbation_force)
    self._perturbation_period = 1.0 / float(perturbation_rate)

    self._hand_orientation = hand_orientation_module.checked(hand_orientation)
    self._randomization = randomization_module.checked(randomization)
    self._latency, self._pending = 0, None  # The episode's action latency, and its action.
    self._arena = arena_module.Arena()
    if self._hand_orientation != 'up':
      self._arena.table.remove()  # Only the fingers may hold what they let go of.
    self._arena.attach(hand)
    self._arena.add_free_entity(obj)
    self._monitor = grasp.GraspMonitor(self._arena, hand, obj)
    ranges = randomization_module.ranges_of(self._randomization)
    self._randomizer = randomization_module.Randomizer(hand, obj, ranges) if ranges else None
    self._physics_options = PhysicsOptions.of(physics)
    self._arena.mjcf_model.option.set_attributes(**{
        k: v for k, v in dataclasses.asdict(self._physics_options).items() if k != 'timestep'})
    self.set_timesteps(CONTROL_TIMESTEP, self._physics_options.timestep)

    for component, name in OBSERVATION_COMPONENTS.items():
      getattr(hand.observables, name).enabled = component in observations
    self._task_observables = {
        'angular_velocity_about_axis': observable.Generic(
            lambda _: np.float64(self._spin)),
        'axis_angle': observable.Generic(lambda _: np.float64(self._axis_angle)),
        'fingertip_contacts': observable.Generic(
            lambda _: np.int64(self._state.num_contacts)),
        'fingertips_only': observable.Generic(
            lambda _: np.bool_(not self._state.other_hand_contact)),
    }
    for obs in self._task_observables.values():
      obs.enabled = log_observables
    for obs in obj.observables.as_dict().values():
      obs.enabled = log_observables

  @property
  def root_entity(self):
    return self._arena

  @property
  def task_observables(self):
    return self._task_observables

  @property
  def physics_options(self):
    return self._physics_options

  @property
  def hand(self):
    return self._hand

  @property
  def object(self):
    return self._object

  @property
  def axis(self):
    """The unit axis k, in the hand frame."""
    return self._axis

  @property
  def action_scale(self):
    """Set-point change (rad) per control step at action 1."""
    return self._action_scale

  @property
  def initializer(self):
    return self._initializer

  @property
  def grasp_state(self):
    return self._state

  @property
  def axis_angle(self):
    """phi: the angle between w and k (0 while the object is still)."""
    return self._axis_angle

  def action_spec(self, physics):
    del physics  # Unused.
    return specs.BoundedArray(
        shape=(len(self._hand.actuators),), dtype=np.float64,
        minimum=-1.0, maximum=1.0,
        name='\t'.join(a.name for a in self._hand.actuators))

  def after_compile(self, physics, random_state):
    self._monitor.after_compile(physics)
    # Observables are evaluated once at compile time, before any state is read.
    self._set_state(grasp.GraspState.empty(len(self._hand.fingertips)))
    ctrlrange = physics.bind(self._hand.actuators).ctrlrange
    self._ctrl_low, self._ctrl_high = ctrlrange[:, 0].tolist(), ctrlrange[:, 1].tolist()
    self._initializer.after_compile(physics, self._monitor)

  @property
  def hand_orientation(self):
    """The hand's mounting, as given: a name, 'random', or a rotation matrix (lists)."""
    return self._hand_orientation

  @property
  def randomization(self):
    """The physics drawn each episode, as given: None, a name, or {parameter: [low, high]}."""
    return self._randomization

  def initialize_episode(self, physics, random_state):
    random_mounting = self._hand_orientation == hand_orientation_module.RANDOM
    if self._hand_orientation != 'up':  # The gravity of the bank: palm up for a random mounting.
      physics.model.opt.gravity[:] = (
          hand_orientation_module.GRAVITY if random_mounting else hand_orientation_module.gravity(
              hand_orientation_module.rotation(self._hand_orientation, random_state)))
    if not random_mounting and self._randomizer is None:
      self._initializer(physics, random_state)
    else:  # A banked grasp, settled again under the episode's gravity and physics.
      self._initializer.ensure_bank(physics)  # Before the first draw: under the nominal model.
      if random_mounting:
        physics.model.opt.gravity[:] = hand_orientation_module.gravity(
            hand_orientation_module.rotation(self._hand_orientation, random_state))
      if self._randomizer is not None:
        self._latency = self._randomizer(physics, random_state)
        self._pending = np.zeros(len(self._hand.actuators))
      self._initializer.resettle(physics, random_state)
    self._next_perturbation = 0.0
    self._update_state(physics)

  def before_step(self, physics, action, random_state):
    action = np.asarray(action, dtype=np.float64)
    if action.shape != (len(self._ctrl_low),):
      raise ValueError(f'Action has shape {action.shape}; expected '
                       f'({len(self._ctrl_low)},), one set-point change per joint.')
    if self._latency:  # This step applies the last step's action; this one waits.
      if not np.isfinite(action).all():
        raise ValueError(f'Action must be finite; got {action}.')
      action, self._pending = self._pending, action
    # Fifteen numbers: Python floats cost less than numpy calls here, right
    # after the physics, when numpy's machinery is out of the caches.
    setpoints = []
    for a, q, low, high in zip(action.tolist(), self._hand.joint_setpoints(physics).tolist(),
                               self._ctrl_low, self._ctrl_high):
      if not math.isfinite(a):
        raise ValueError(f'Action must be finite; got {action}.')
      q += self._action_scale * (-1.0 if a < -1.0 else 1.0 if a > 1.0 else a)
      setpoints.append(low if q < low else high if q > high else q)
    self._hand.set_joint_setpoints(physics, setpoints)
    if self._perturbation_force and physics.time() >= self._next_perturbation:
      direction = random_state.normal(size=3)
      direction /= np.linalg.norm(direction)
      physics.data.xfrc_applied[self._object.body_id, :3] = (
          self._perturbation_force * direction)
      self._next_perturbation += self._perturbation_period

  def after_step(self, physics, random_state):
    self._update_state(physics)

  def _update_state(self, physics):
    self._set_state(self._monitor.read(physics))

  def _set_state(self, state):
    """Computes the reward's inputs and the reward once per control step."""
    self._state = state
    wx, wy, wz = state.angular_velocity.tolist()
    kx, ky, kz = self._axis_components
    self._spin = wx * kx + wy * ky + wz * kz
    speed = math.sqrt(wx * wx + wy * wy + wz * wz)
    self._axis_angle = (math.acos(min(1.0, max(-1.0, self._spin / speed)))
                        if speed > 1e-9 else 0.0)
    held = (state.num_contacts >= 3 and self._axis_angle <= PHI_MAX
            and not state.other_hand_contact)
    self._reward = min(R_MAX, self._spin) if held else min(0.0, self._spin)
    self._reward -= self._sink_cost * state.depth
    if state.dropped:
      self._reward -= self._drop_penalty

  def get_reward(self, physics):
    return self._reward

  def should_terminate_episode(self, physics):
    return self._state.dropped

  def get_discount(self, physics):
    return 0.0 if self._state.dropped else 1.0
