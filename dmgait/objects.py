"""The manipulated objects: one Entity per shape, each about 0.1 kg (about 1 N).

The paper's five (`SHAPES`) are MJCF files in `xml/objects/`. The novel shapes
(`NOVEL`) are built from parameters on the template `xml/objects/novel.xml`:
boxes and ellipsoids of several aspect ratios, capsules, a truncated cone, and convex
hulls of random points drawn from a seed, all about the paper's size (3–4.5 cm
from centre to most of the surface). `HELD_OUT` names those no training may see;
`TRAINING` the rest.
"""

from dm_control import composer
from dm_control import mjcf
from dm_control.composer.observation import observable
import mujoco
import numpy as np

from dmgait import assets

# Easiest first, as in the paper.
SHAPES = ('sphere', 'cylinder', 'icosahedron', 'dodecahedron', 'cube')


def _frustum(bottom, top, height, sides=16):
  """Vertices of a truncated cone about z: two polygons of `sides`, radii `bottom` and `top`."""
  angles = np.arange(sides) * 2 * np.pi / sides
  ring = lambda radius, z: np.stack([radius * np.cos(angles), radius * np.sin(angles),
                                     np.full(sides, z)], axis=1)
  return np.vstack([ring(bottom, -height / 2), ring(top, height / 2)])


def _hull(seed, points=14, radii=(0.030, 0.042)):
  """`points` vertices in random directions at random radii (m), from `seed`."""
  rng = np.random.RandomState(seed)
  directions = rng.normal(size=(points, 3))
  directions /= np.linalg.norm(directions, axis=1, keepdims=True)
  return directions * rng.uniform(*radii, size=(points, 1))


# name: (geom type, its size (m) or, for a mesh, its vertices).
NOVEL = {
    'box_125': ('box', (0.0345, 0.0276, 0.0276)),
    'box_150': ('box', (0.036, 0.024, 0.024)),
    'plate_080': ('box', (0.031, 0.031, 0.025)),
    'ellipsoid_120': ('ellipsoid', (0.039, 0.0325, 0.0325)),
    'ellipsoid_085': ('ellipsoid', (0.036, 0.036, 0.0306)),
    'capsule_10': ('capsule', (0.028, 0.010)),
    **{f'hull_{seed}': ('mesh', _hull(seed)) for seed in range(5)},
    'box_175': ('box', (0.0385, 0.022, 0.022)),
    'ellipsoid_egg': ('ellipsoid', (0.040, 0.034, 0.029)),
    'capsule_20': ('capsule', (0.025, 0.020)),
    'frustum': ('mesh', _frustum(0.036, 0.024, 0.05)),
    'hull_100': ('mesh', _hull(100)),
    'hull_101': ('mesh', _hull(101)),
}
HELD_OUT = ('box_175', 'ellipsoid_egg', 'capsule_20', 'frustum', 'hull_100', 'hull_101')
TRAINING = tuple(name for name in NOVEL if name not in HELD_OUT)
ALL_SHAPES = SHAPES + tuple(NOVEL)


class Object(composer.Entity):
  """A rigid shape from `xml/objects/`, given a free joint by the arena."""

  def _build(self, shape):
    if shape not in ALL_SHAPES:
      raise ValueError(f'Unknown object {shape!r}; allowed: {", ".join(ALL_SHAPES)}.')
    self._shape = shape
    if shape in SHAPES:
      self._mjcf_root = mjcf.from_path(assets.path('objects', f'{shape}.xml'))
    else:
      self._mjcf_root = mjcf.from_path(assets.path('objects', 'novel.xml'))
      self._mjcf_root.model = shape
      kind, parameters = NOVEL[shape]
      if kind == 'mesh':
        self._mjcf_root.asset.add('mesh', name=shape,
                                  vertex=np.asarray(parameters).round(5).ravel())
        self._mjcf_root.worldbody.add('geom', name=shape, dclass='object', type='mesh',
                                      mesh=shape)
      else:
        self._mjcf_root.worldbody.add('geom', name=shape, dclass='object', type=kind,
                                      size=parameters)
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
