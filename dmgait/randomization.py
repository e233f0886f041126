"""Randomised physics: each episode's object and hand drawn about the nominal model.

The draws are `dm_control.composer.variation` distributions, applied by a
`composer.variation.PhysicsVariator` at every episode's start to the values the
model was compiled with, so that episodes never compound. A scale multiplies
its nominal value; an offset is added to it. One draw of a scale is shared,
through a `VariationBroadcaster`, by every attribute it scales (the object's
mass and inertia; its size and its geometry, bounds and inertia; the friction
of the object and of the fingertips, since a contact takes the larger of its
two geoms' coefficients). A mesh's vertices and the body's collision tree,
which no binding reaches, are scaled by hand with the size's draw.

Ranges are (low, high) per parameter. `"held_out"` is `"train"` widened to
1.5 times its half-widths about the same centre, beyond it at both ends (a
friction stays at least 0; the latency, 0 or 1 steps, is the same).
"""

import numpy as np
from dm_control import mjcf
from dm_control.composer import variation
from dm_control.composer.variation import distributions
from dm_control.composer.variation import variation_broadcaster

# Each parameter: what it varies, and its least physical value.
PARAMETERS = {
    'object_mass': ('scale of the object\'s mass, and its inertia with it', 0.0),
    'object_size': ('scale of the object\'s shape (its inertia as the square)', 0.0),
    'object_friction': ('scale of the sliding friction of the object and the fingertips', 0.0),
    'torsional_friction': ('scale of their torsional friction', 0.0),
    'com_offset': ('offset (m) of the object\'s centre of mass along each axis', None),
    'servo_gain': ('scale of the joint servos\' stiffness kp', 0.0),
    'joint_damping': ('scale of the joints\' damping', 0.0),
    'torque_limit': ('scale of the servos\' torque limit', 0.0),
    'joint_friction': ('dry friction (N m) of every joint', 0.0),
    'armature': ('scale of the joints\' armature', 0.0),
    'latency': ('control steps an action waits before it is applied, 0 or 1', 0.0),
}

TRAIN = dict(object_mass=(0.7, 1.3), object_size=(0.95, 1.05), object_friction=(0.6, 1.4),
             torsional_friction=(0.5, 1.5), com_offset=(-0.004, 0.004),
             servo_gain=(0.7, 1.3), joint_damping=(0.5, 1.5), torque_limit=(0.8, 1.2),
             joint_friction=(0.0, 0.01), armature=(0.5, 1.5), latency=(0, 1))


def widened(ranges, factor):
  """`ranges` with each half-width times `factor` about its centre, kept physical."""
  wide = {}
  for name, (low, high) in ranges.items():
    centre, half = (low + high) / 2, factor * (high - low) / 2
    least = PARAMETERS[name][1]
    wide[name] = (centre - half if least is None else max(least, centre - half), centre + half)
  if 'latency' in ranges:  # Whole steps, 0 or 1: already as wide as it goes.
    wide['latency'] = ranges['latency']
  return wide


NAMED = {'none': {}, 'train': TRAIN, 'held_out': widened(TRAIN, 1.5)}


def checked(value):
  """`value` as a task option records it: None, a name of `NAMED`, or {parameter: [low, high]}.

  Raises:
    ValueError: for anything else, saying what is allowed.
  """
  if value is None or value == 'none':
    return None
  if isinstance(value, str):
    if value not in NAMED:
      raise ValueError(f'Unknown randomization {value!r}; allowed: {", ".join(NAMED)}, or a '
                       f'dict of [low, high] over {", ".join(PARAMETERS)}.')
    return value
  if not isinstance(value, dict):
    raise ValueError(f'randomization must be one of {", ".join(NAMED)} or a dict of '
                     f'[low, high] over {", ".join(PARAMETERS)}; got {value!r}.')
  unknown = set(value) - set(PARAMETERS)
  if unknown:
    raise ValueError(f'Unknown randomization parameters {sorted(unknown)}; allowed: '
                     f'{", ".join(PARAMETERS)}.')
  ranges = {}
  for name, bounds in value.items():
    try:
      low, high = (float(b) for b in bounds)
    except (TypeError, ValueError):
      low = high = float('nan')
    least = PARAMETERS[name][1]
    if not (np.isfinite(low) and np.isfinite(high) and low <= high) or (
        least is not None and low < least):
      raise ValueError(f'randomization {name} must be [low, high] with low <= high'
                       f'{"" if least is None else f" and low >= {least:g}"}; got {bounds!r}.')
    if name == 'latency' and not (low in (0, 1) and high in (0, 1)):
      raise ValueError(f'randomization latency must be [low, high] of 0 or 1 control steps; '
                       f'got {bounds!r}.')
    ranges[name] = [low, high]
  return ranges


def ranges_of(value):
  """The (low, high) of each randomised parameter of a `checked` value."""
  if value is None:
    return {}
  return dict(NAMED[value]) if isinstance(value, str) else {k: tuple(v) for k, v in value.items()}


def _shared(distribution, count):
  """`count` proxies that all give the same draw of `distribution` each episode."""
  broadcaster = variation_broadcaster.VariationBroadcaster(distribution)
  return [broadcaster.get_proxy() for _ in range(count)]


class _Entries(variation.Variation):
  """The nominal array with some entries multiplied by scales: {entry: scale}."""

  def __init__(self, scales):
    self._scales = dict(scales)

  def __call__(self, initial_value=None, current_value=None, random_state=None):
    value = np.array(initial_value, dtype=float)
    for entry, scale in self._scales.items():
      value[entry] *= variation.evaluate(scale, random_state=random_state)
    return value


class _Scaled(variation.Variation):
  """The nominal value times a scale's draw."""

  def __init__(self, scale):
    self._scale = scale

  def __call__(self, initial_value=None, current_value=None, random_state=None):
    return np.asarray(initial_value) * variation.evaluate(self._scale, random_state=random_state)


class _Offset(variation.Variation):
  """The nominal value plus a draw of `distribution` for each of its entries."""

  def __init__(self, distribution):
    self._distribution = distribution

  def __call__(self, initial_value=None, current_value=None, random_state=None):
    initial = np.asarray(initial_value)
    return initial + variation.evaluate(self._distribution, initial, initial, random_state)


class Randomizer:
  """Draws an episode's physics for a hand and an object, over `ranges_of`'s ranges.

  The object's draws are one per episode; the hand's one per joint (or servo).
  """

  def __init__(self, hand, obj, ranges):
    self.ranges = dict(ranges)
    self._variator = variation.PhysicsVariator()
    uniform = lambda name: distributions.Uniform(*self.ranges[name])
    body = mjcf.get_attachment_frame(obj.mjcf_model)
    mass = size = None
    if 'object_mass' in self.ranges:
      mass = _shared(uniform('object_mass'), 2)
      self._variator.bind_attributes(body, mass=_Scaled(mass[0]))
    if 'object_size' in self.ranges:  # Its geometry, inertia and bounds, and its mesh.
      size = _shared(uniform('object_size'), 6)
      self._variator.bind_attributes(obj.geom, size=_Scaled(size[0]), rbound=_Scaled(size[1]),
                                     aabb=_Scaled(size[2]))
    if mass or size:  # At a fixed mass, inertia grows as the square of the size.
      inertia = (mass[1] if mass else 1.0) * (size[3] * size[4] if size else 1.0)
      self._variator.bind_attributes(body, inertia=_Scaled(inertia))
    self._size, self._object = (size[5] if size else None), obj
    self._nominal = None  # The object's mesh vertices and bounding boxes as compiled.
    if 'com_offset' in self.ranges:
      self._variator.bind_attributes(body, ipos=_Offset(uniform('com_offset')))
    contact_geoms = (obj.geom,) + tuple(hand.fingertips)
    scales = [{} for _ in contact_geoms]
    for name, entry in (('object_friction', 0), ('torsional_friction', 1)):
      if name in self.ranges:
        for geom_scales, proxy in zip(scales, _shared(uniform(name), len(contact_geoms))):
          geom_scales[entry] = proxy
    for geom, geom_scales in zip(contact_geoms, scales):
      if geom_scales:
        self._variator.bind_attributes(geom, friction=_Entries(geom_scales))
    for actuator in hand.actuators:
      if 'servo_gain' in self.ranges:  # kp, and the bias -kp that makes it a servo.
        gain, bias = _shared(uniform('servo_gain'), 2)
        self._variator.bind_attributes(actuator, gainprm=_Entries({0: gain}),
                                       biasprm=_Entries({1: bias}))
      if 'torque_limit' in self.ranges:
        self._variator.bind_attributes(actuator, forcerange=_Scaled(uniform('torque_limit')))
    for joint in hand.joints:
      for name, attribute in (('joint_damping', 'damping'), ('armature', 'armature')):
        if name in self.ranges:
          self._variator.bind_attributes(joint, **{attribute: _Scaled(uniform(name))})
      if 'joint_friction' in self.ranges:
        self._variator.bind_attributes(joint, frictionloss=uniform('joint_friction'))
    low, high = self.ranges.get('latency', (0, 0))
    self._latency = distributions.UniformChoice(list(range(round(low), round(high) + 1)))

  def __call__(self, physics, random_state):
    """Sets this episode's draw on `physics`; returns its action latency (control steps)."""
    self._variator.apply_variations(physics, random_state)
    if self._size is not None:
      self._scale_geometry(physics, variation.evaluate(self._size, random_state=random_state))
    return int(self._latency(random_state=random_state))

  def _scale_geometry(self, physics, scale):
    """Scales what a geom binding does not reach: the mesh and the body's collision tree."""
    model = physics.model
    body = self._object.body_id
    trees = slice(model.body_bvhadr[body], model.body_bvhadr[body] + model.body_bvhnum[body])
    mesh = physics.bind(self._object.geom).dataid
    verts = (slice(model.mesh_vertadr[mesh], model.mesh_vertadr[mesh] + model.mesh_vertnum[mesh])
             if mesh >= 0 else slice(0, 0))
    if self._nominal is None:
      self._nominal = model.bvh_aabb[trees].copy(), model.mesh_vert[verts].copy()
    model.bvh_aabb[trees] = self._nominal[0] * scale
    model.mesh_vert[verts] = self._nominal[1] * scale
