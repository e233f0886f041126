"""The manipulated objects: one Entity per shape, each about 0.1 kg (about 1 N)."""

from dm_control import composer
from dm_control import mjcf
from dm_control.composer.observation import observable
import mujoco
import numpy as np

from dmgait import assets

# Easiest first, as in the paper.
SHAPES = ('sphere', 'cylinder', 'icosahedron', 'dodecahedron', 'cube')


class Object(composer.Entity):
  """A rigid shape from `xml/objects/`, given a free joint by the arena."""

  def _build(self, shape):
    if shape not in SHAPES:
      raise ValueError(f'Unknown object {shape!r}; allowed: {", ".join(SHAPES)}.')
    self._shape = shape
    self._mjcf_root = mjcf.from_path(assets.path('objects', f'{shape}.xml'))
    self._geom = self._mjcf_root.find('geom', shape)

  def _build_observables(self):
    return ObjectObservables(self)

  @property
  def mjcf_model(self):
    return self._mjcf_root

  @property
  def shape(self):
    return self._shape

  @property
  def geom(self):
    return self._geom

  def after_compile(self, physics, random_state):
    del random_state  # Unused.
    frame = mjcf.get_attachment_frame(self._mjcf_root)
    self._body_id = physics.bind(frame).element_id
    self._qpos_address = physics.bind(mjcf.get_frame_freejoint(self._mjcf_root)).qposadr
    self._velocity = np.zeros(6)

  @property
  def body_id(self):
    """The MuJoCo id of the body the free joint moves."""
    return self._body_id

  @property
  def qpos_address(self):
    """Where the free joint's 7 coordinates (position, quaternion) start in qpos."""
    return self._qpos_address

  def velocity(self, physics):
    """[angular, linear] velocity of the object's centre in the world frame."""
    mujoco.mj_objectVelocity(physics.model.ptr, physics.data.ptr,
                             mujoco.mjtObj.mjOBJ_BODY, self._body_id,
                             self._velocity, 0)
    return self._velocity


class ObjectObservables(composer.Observables):
  """Object state, in the world frame: for the task and for logging, not the policy."""

  @composer.observable
  def position(self):
    return observable.Generic(
        lambda physics: physics.data.xpos[self._entity.body_id].copy())

  @composer.observable
  def orientation(self):
    return observable.Generic(
        lambda physics: physics.data.xquat[self._entity.body_id].copy())

  @composer.observable
  def angular_velocity(self):
    return observable.Generic(
        lambda physics: self._entity.velocity(physics)[:3].copy())

  @composer.observable
  def linear_velocity(self):
    return observable.Generic(
        lambda physics: self._entity.velocity(physics)[3:].copy())
