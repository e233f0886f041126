"""The five-finger hand: an Entity holding the MJCF model, its touch and its observables."""

from dm_control import composer
from dm_control import mjcf
from dm_control.composer.observation import observable
from dm_control.composer.variation import distributions
from dm_control.composer.variation import noises
import numpy as np

from dmgait import assets
from dmgait import touch

NUM_FINGERS = 5


def _as_slice(indices):
  """A slice where the indices run without gaps (cheaper to index), else an array."""
  indices = np.asarray(indices)
  if np.array_equal(indices, np.arange(indices[0], indices[0] + len(indices))):
    return slice(int(indices[0]), int(indices[0]) + len(indices))
  return indices


def _gaussian(scale):
  return noises.Additive(distributions.Normal(scale=scale)) if scale else None


class Hand(composer.Entity):
  """A fully actuated, position-controlled, torque-limited five-finger hand.

  Touch observables are refreshed by the entity's own `initialize_episode` and
  `after_step` hooks, which run after the task's, so they read the state that the
  task's initializer and the physics step left.
  """

  def _build(self, name='hand', joint_position_noise=0.0,
             joint_setpoint_noise=0.0, contact_position_noise=0.0,
             contact_force_noise=0.0):
    """Builds the hand.

    Args:
      name: the entity's name, the prefix of its observables.
      joint_position_noise: std (rad) of Gaussian noise on observed q.
      joint_setpoint_noise: std (rad) of Gaussian noise on observed q_d.
      contact_position_noise: std (m) of Gaussian noise on sensed contact
        positions; it reaches the derived contact normals too.
      contact_force_noise: relative std of Gaussian noise on sensed normal forces.
    """
    self._mjcf_root = mjcf.from_path(assets.path('hand.xml'))
    self._mjcf_root.model = name
    self._joints = tuple(self._mjcf_root.find_all('joint'))
    self._actuators = tuple(self._mjcf_root.find_all('actuator'))
    self._fingertips = tuple(
        self._mjcf_root.find('geom', f'finger{i}_tip') for i in range(NUM_FINGERS))
    self._finger_bases = tuple(
        self._mjcf_root.find('body', f'finger{i}') for i in range(NUM_FINGERS))
    self._touch_sensors = tuple(
        self._mjcf_root.find('sensor', f'finger{i}_touch') for i in range(NUM_FINGERS))
    self._tip_centre_sensors = tuple(
        self._mjcf_root.find('sensor', f'finger{i}_tip_centre') for i in range(NUM_FINGERS))
    self._palm = self._mjcf_root.find('geom', 'palm')
    self._palm_frame = self._mjcf_root.find('site', 'palm_frame')
    self._noise = dict(q=joint_position_noise, q_d=joint_setpoint_noise)
    self._touch = touch.FingertipTouch(
        NUM_FINGERS, contact_position_noise, contact_force_noise)

  def _build_observables(self):
    return HandObservables(self)

  @property
  def mjcf_model(self):
    return self._mjcf_root

  @property
  def joints(self):
    """The 15 hinges, finger by finger: roll, proximal flexion, distal flexion."""
    return self._joints

  @property
  def actuators(self):
    """One position actuator per joint, in the order of `joints`."""
    return self._actuators

  @property
  def fingertips(self):
    """The five fingertip sphere geoms."""
    return self._fingertips

  @property
  def finger_azimuths(self):
    """Each finger's direction from the palm's centre, about the hand's z (rad)."""
    return np.array([np.arctan2(b.pos[1], b.pos[0]) for b in self._finger_bases])

  @property
  def palm(self):
    """The palm geom."""
    return self._palm

  @property
  def palm_frame(self):
    """The site whose frame is the hand frame."""
    return self._palm_frame

  @property
  def touch(self):
    """The fingertip touch sensor, refreshed every control step."""
    return self._touch

  @property
  def noise(self):
    """Observation noise scales of the proprioceptive observables."""
    return self._noise

  def after_compile(self, physics, random_state):
    del random_state  # Unused.
    self._qpos_index = _as_slice(physics.bind(self._joints).qposadr)
    self._actuator_index = _as_slice(physics.bind(self._actuators).element_id)
    self._touch.after_compile(
        physics, contact_sensors=self._touch_sensors,
        centre_sensors=self._tip_centre_sensors,
        frame_site_id=physics.bind(self._palm_frame).element_id)

  def initialize_episode(self, physics, random_state):
    self._touch.update(physics, random_state)

  def after_step(self, physics, random_state):
    self._touch.update(physics, random_state)

  def joint_positions(self, physics):
    return physics.data.ptr.qpos[self._qpos_index].copy()

  def joint_setpoints(self, physics):
    return physics.data.ptr.ctrl[self._actuator_index].copy()

  def set_joint_setpoints(self, physics, setpoints):
    physics.data.ptr.ctrl[self._actuator_index] = setpoints


class HandObservables(composer.Observables):
  """Proprioception and touch: the paper's observation (eq. 1), in the hand frame."""

  @composer.observable
  def joint_positions(self):
    """q: the 15 joint angles."""
    return observable.Generic(
        self._entity.joint_positions,
        corruptor=_gaussian(self._entity.noise['q']))

  @composer.observable
  def joint_setpoints(self):
    """q_d: the 15 position set-points the servos are driving to."""
    return observable.Generic(
        self._entity.joint_setpoints,
        corruptor=_gaussian(self._entity.noise['q_d']))

  @composer.observable
  def fingertip_contact_positions(self):
    """c: per fingertip, where it touches (5x3, m); zeros when it touches nothing."""
    return observable.Generic(lambda _: self._entity.touch.positions)

  @composer.observable
  def fingertip_contact_forces(self):
    """t_n: per fingertip, the total normal force (5, N)."""
    return observable.Generic(lambda _: self._entity.touch.forces)

  @composer.observable
  def gravity(self):
    """g: the direction of gravity in the hand frame (a unit 3-vector), as a wrist IMU's."""
    def direction(physics):
      palm = physics.bind(self._entity.palm_frame).xmat.reshape(3, 3)
      gravity = palm.T @ physics.model.opt.gravity
      return gravity / np.linalg.norm(gravity)
    return observable.Generic(direction)

  @composer.observable
  def fingertip_contact_normals(self):
    """n_hat: per fingertip, the unit contact normal pointing out of it (5x3)."""
    return observable.Generic(lambda _: self._entity.touch.normals)
