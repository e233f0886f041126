"""Initial states: Stable Grasp Sampling (the paper's Alg. 1) and its fixed baseline.

Both place the object, put each fingertip at a target by inverse kinematics, set
joint positions and set-points alike, and let the physics settle for `t_s`
seconds; the soft contacts resolve any overlap. SGS draws many such grasps into
a bank on disk, so a reset only copies a stored state and never recompiles.
Options outside the paper start some episodes elsewhere: along the scripted
gait, or at states that a search of random moves reached from SGS grasps.
"""

from dm_control import composer
import mujoco
import numpy as np
import tqdm

from dmgait import grasp
from dmgait import grasp_bank
from dmgait import inverse_kinematics
from dmgait import task as task_module


# Bump when the sampling code changes, so banks on disk are rebuilt.
_ALGORITHM_VERSION = 1
# Objects' geoms alone are in geom group 2 (xml/objects/common.xml).
_OBJECT_GROUP = np.array([0, 0, 1, 0, 0, 0], np.uint8)
_RAY_NUDGES = np.concatenate([np.zeros((1, 3)), 1e-6 * np.eye(3)])
# MuJoCo resets the state after these; a search discards the move.
_DIVERGED = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
             mujoco.mjtWarning.mjWARN_BADQACC)


def directions(azimuth, height=0.0):
  """Unit vectors of the hand frame at each `azimuth` (rad about z), rising `height` per unit out."""
  vectors = np.stack([np.cos(azimuth), np.sin(azimuth),
                      np.broadcast_to(height, np.shape(azimuth))], axis=1)
  return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)


def _axis_angle_quat(axis, angle):
  quat = np.zeros(4)
  mujoco.mju_axisAngle2Quat(quat, np.asarray(axis, float), angle)
  return quat


def _mul_quat(a, b):
  out = np.zeros(4)
  mujoco.mju_mulQuat(out, a, b)
  return out


class _SettledGrasps(composer.Initializer):
  """Resets to one of a set of settled grasps; subclasses say how the set is made."""

  def __init__(self, hand, obj, axis, settle_time):
    self._hand = hand
    self._object = obj
    self._axis = task_module.unit_axis(axis)
    self._settle_time = float(settle_time)
    self._bank = None
    self._bank_key = None
    self._compiled = False

  @property
  def bank(self):
    """The grasps, loaded or built at the first reset.

    A dict of arrays `qpos`, `qvel`, `ctrl`, `contacts` (one row per grasp) and
    the int `attempts` it took to find them.
    """
    return self._bank

  @property
  def acceptance_rate(self):
    return len(self._bank['qpos']) / self._bank['attempts']

  @property
  def contact_histogram(self):
    """How many grasps have 0, 1, ..., 5 fingertips on the object."""
    return np.bincount(self._bank['contacts'], minlength=len(self._hand.fingertips) + 1)

  def _params(self):
    """Everything besides the compiled model that the grasps depend on."""
    return dict(kind=type(self).__name__, version=_ALGORITHM_VERSION,
                axis=self._axis.round(9).tolist(), settle_time=self._settle_time)

  def after_compile(self, physics, monitor):
    """Marks the grasps for a check against the newly compiled model.

    The check waits for the first reset: composer runs the task's hooks before
    the entities', whose model indices the grasps need.

    Args:
      physics: the compiled simulation.
      monitor: the task's `grasp.GraspMonitor`, which judges a settled grasp.
    """
    del physics  # Used at the next reset.
    self._monitor = monitor
    self._compiled = True

  def _prepare(self, physics):
    self._compiled = False
    key = grasp_bank.model_key(physics.model.ptr, self._params())
    if key == self._bank_key:  # The same model, recompiled: keep the bank.
      return
    self._ik = inverse_kinematics.FingertipIK(physics, self._hand)
    self._hand_qpos = np.array(physics.bind(self._hand.joints).qposadr)
    self._object_qpos = self._object.qpos_address
    # Another bank's build may have just reset the data: place the frames again.
    mujoco.mj_kinematics(physics.model.ptr, physics.data.ptr)
    frame = physics.bind(self._hand.palm_frame)
    self._frame_pos = frame.xpos.copy()
    self._frame_rot = frame.xmat.reshape(3, 3).copy()
    self._frame_quat = np.zeros(4)
    mujoco.mju_mat2Quat(self._frame_quat, frame.xmat.copy())
    self._ray_geom = np.zeros(1, np.int32)  # mj_ray writes the hit geom here.
    self._scratch = mujoco.MjData(physics.model.ptr)
    self._tip_radius = float(physics.bind(self._hand.fingertips[0]).size[0])
    self._bank = self._make_bank(physics, key)
    self._bank_key = key
    # Building settled grasps on this physics: start the episode afresh.
    mujoco.mj_resetData(physics.model.ptr, physics.data.ptr)

  def _make_bank(self, physics, key):
    raise NotImplementedError

  def touching_distances(self, physics, object_position, object_quaternion,
                         directions):
    """Distances from the object's centre at which a fingertip centre touches it.

    Casts a ray at the posed object along each direction (hand frame), so a cube
    is farther at its corners than at its faces.
    """
    data = self._scratch
    start = self._object_qpos
    data.qpos[start:start + 3] = self._frame_pos + self._frame_rot @ object_position
    data.qpos[start + 3:start + 7] = _mul_quat(self._frame_quat, object_quaternion)
    mujoco.mj_kinematics(physics.model.ptr, data)
    centre = data.qpos[start:start + 3].copy()
    far = 1.0  # Well outside any object.
    distances = []
    for direction in directions @ self._frame_rot.T:
      hit = -1.0
      # A ray through an exact edge or vertex of a mesh can slip past it:
      # nudge it by a microradian until it hits.
      for nudge in _RAY_NUDGES:
        ray = direction + nudge
        ray /= np.linalg.norm(ray)
        hit = mujoco.mj_ray(physics.model.ptr, data, centre + far * ray, -ray,
                            _OBJECT_GROUP, 1, -1, self._ray_geom)
        if hit >= 0:
          break
      if hit < 0:
        raise RuntimeError(f'No ray from outside hits the {self._object.shape}.')
      distances.append(far - hit + self._tip_radius)
    return np.array(distances)

  def settle(self, physics, object_position, object_quaternion, fingertip_targets):
    """Places a grasp given in the hand frame, settles it and returns its state.

    Args:
      physics: the simulation; its state is overwritten.
      object_position: the object's centre.
      object_quaternion: the object's orientation.
      fingertip_targets: (5, 3) fingertip sphere centres.

    Returns:
      The settled `grasp.GraspState`.
    """
    targets = self._frame_pos + fingertip_targets @ self._frame_rot.T
    q = self._ik.solve(targets)
    with physics.reset_context():
      physics.data.qpos[self._hand_qpos] = q
      self._hand.set_joint_setpoints(physics, q)
      physics.data.qpos[self._object_qpos:self._object_qpos + 3] = (
          self._frame_pos + self._frame_rot @ object_position)
      physics.data.qpos[self._object_qpos + 3:self._object_qpos + 7] = _mul_quat(
          self._frame_quat, object_quaternion)
    physics.step(round(self._settle_time / physics.timestep()))
    physics.forward()  # Sensors describe the settled state, not the last step's start.
    return self._monitor.read(physics)

  def ensure_bank(self, physics):
    """Loads or builds the bank for the compiled model, if not done; returns it."""
    if self._compiled:
      self._prepare(physics)
    return self._bank

  def __call__(self, physics, random_state):
    self.ensure_bank(physics)
    self.restore(physics, random_state.randint(len(self._bank['qpos'])))

  def restore(self, physics, index):
    """Puts the simulation in banked grasp `index`."""
    _place(physics, {name: self._bank[name][index] for name in ('qpos', 'qvel', 'ctrl')})
    physics.forward()


def turn_about(axis, before, after):
  """The angle (rad) about `axis` of the small rotation from `before` to `after`.

  Orientations are quaternions in the frame of the unit `axis`; summed over
  control steps this is the integral of w.k that the reward collects.
  """
  change, spin = np.zeros(4), np.zeros(3)
  mujoco.mju_negQuat(change, before)
  mujoco.mju_mulQuat(change, after, change.copy())
  mujoco.mju_quat2Vel(spin, change, 1.0)
  return float(spin @ axis)


def _place(physics, row):
  """Sets the state of a bank row (a snapshot); derived quantities are not updated."""
  physics.data.qpos[:], physics.data.qvel[:], physics.data.ctrl[:] = (
      row['qpos'], row['qvel'], row['ctrl'])


def _snapshot(physics, state):
  return dict(qpos=physics.data.qpos.copy(), qvel=physics.data.qvel.copy(),
              ctrl=physics.data.ctrl.copy(), contacts=state.num_contacts)


def _stack(rows, attempts):
  bank = {name: np.stack([row[name] for row in rows]) for name in rows[0]}
  bank['attempts'] = attempts
  return bank


class StableGraspSampler(_SettledGrasps):
  """Stable Grasp Sampling: diverse settled grasps with at least `min_contacts`.

  Object pose: the grasp centre plus Gaussian noise; orientation a uniform turn
  about the task's axis of the object's canonical pose, then a small tilt about
  a random perpendicular axis. Hand pose: each fingertip's centre drawn in an
  annulus around the object, in that finger's sector, whose inner radius lies
  inside the object and outer radius outside it, so that a fingertip is about
  as likely to touch as to stay free.
  """

  def __init__(self, hand, obj, axis, bank_size=1000, settle_time=0.5,
               min_contacts=2, annulus=(0.7, 1.3), sector=np.deg2rad(40.0),
               height_spread=0.4, position_noise=0.005, max_tilt=0.15, seed=0,
               cache_dir=None):
    """Initializes the sampler.

    Args:
      hand: the `Hand`.
      obj: the `Object`.
      axis: the task's rotation axis in the hand frame.
      bank_size: how many grasps the bank holds.
      settle_time: t_s, how long (s) a sampled grasp settles before the test.
      min_contacts: n_c,min, the fewest fingertips on the object to keep it.
      annulus: inner and outer radius of the fingertip-centre annulus, in units
        of the distance at which a fingertip centre touches the object in that
        direction.
      sector: width (rad) of each finger's sector of the annulus.
      height_spread: each fingertip's direction from the object's centre rises
        or falls by up to this slope.
      position_noise: std (m) of the object's position about the grasp centre.
      max_tilt: largest tilt (rad) of the object's axis away from the task axis.
      seed: the seed of the bank; episodes draw from it with their own seed.
      cache_dir: where banks are kept; `grasp_bank.default_dir()` if None.
    """
    super().__init__(hand, obj, axis, settle_time)
    if bank_size < 1:
      raise ValueError(f'bank_size must be at least 1, got {bank_size}.')
    self._sampler = dict(
        bank_size=int(bank_size), min_contacts=int(min_contacts),
        annulus=[float(a) for a in annulus], sector=float(sector),
        height_spread=float(height_spread), position_noise=float(position_noise),
        max_tilt=float(max_tilt), seed=int(seed))
    self._cache_dir = cache_dir

  def _params(self):
    return dict(super()._params(), **self._sampler)

  def _make_bank(self, physics, key):
    return grasp_bank.load_or_build(
        self.bank_path(key), key, lambda: self._sample_bank(physics))

  def bank_path(self, key, prefix=''):
    """Where the bank of `key` lives: banks of other models or settings lie beside it."""
    axis = '_'.join(f'{a:+.3f}' for a in self._axis)
    name = f'{prefix}{self._object.shape}_{axis}_{key[:12]}.npz'
    path = grasp_bank.default_dir() if self._cache_dir is None else self._cache_dir
    return f'{path}/{name}'

  def _sample_bank(self, physics):
    rng = np.random.RandomState(self._sampler['seed'])
    rows, attempts = [], 0
    # Built once per model and settings, then cached: say so, and show progress.
    bar = tqdm.tqdm(total=self._sampler['bank_size'], unit='grasp', leave=False,
                    desc=f'Sampling stable grasps of the {self._object.shape} (once, then cached)',
                    mininterval=2.0)
    with bar:
      while len(rows) < self._sampler['bank_size']:
        attempts += 1
        state = self.settle(physics, *self.sample_pose(physics, rng))
        if state.num_contacts >= self._sampler['min_contacts'] and not state.dropped:
          rows.append(_snapshot(physics, state))
          bar.update()
        if attempts > 100 * self._sampler['bank_size']:
          raise RuntimeError(
              f'Stable Grasp Sampling kept {len(rows)} of {attempts} grasps of the '
              f'{self._object.shape}; the annulus or the hand cannot hold it.')
    return _stack(rows, attempts)

  def sample_pose(self, physics, rng):
    """Draws (object position, object quaternion, fingertip targets), hand frame."""
    s = self._sampler
    position = np.array(grasp.GRASP_CENTRE) + rng.normal(0.0, s['position_noise'], 3)
    turn = _axis_angle_quat(self._axis, rng.uniform(0.0, 2 * np.pi))
    tilt_axis = np.cross(self._axis, rng.normal(size=3))
    tilt = _axis_angle_quat(tilt_axis / np.linalg.norm(tilt_axis),
                            rng.uniform(0.0, s['max_tilt']))
    quaternion = _mul_quat(tilt, turn)
    count = len(self._hand.fingertips)
    azimuth = self._hand.finger_azimuths + rng.uniform(-0.5, 0.5, count) * s['sector']
    height = rng.uniform(-1.0, 1.0, count) * s['height_spread']
    outward = directions(azimuth, height)
    reach = rng.uniform(*s['annulus'], count) * self.touching_distances(
        physics, position, quaternion, outward)
    return position, quaternion, position + reach[:, None] * outward


class FixedGrasp(_SettledGrasps):
  """The paper's baseline: one grasp with all five fingertips on the object.

  The object sits at the grasp centre in its canonical pose; each fingertip is
  placed on the object's equator in its finger's direction, pressed a fraction
  `press` of the touching distance into it, and the grasp is settled once.
  """

  def __init__(self, hand, obj, axis, settle_time=0.5, press=0.1):
    super().__init__(hand, obj, axis, settle_time)
    self._press = float(press)

  def _make_bank(self, physics, key):
    del key  # One grasp, built in well under a second: no need for a file.
    position = np.array(grasp.GRASP_CENTRE)
    quaternion = np.array([1.0, 0.0, 0.0, 0.0])
    outward = directions(self._hand.finger_azimuths)
    reach = (1.0 - self._press) * self.touching_distances(
        physics, position, quaternion, outward)
    targets = position + reach[:, None] * outward
    state = self.settle(physics, position, quaternion, targets)
    if state.num_contacts < len(self._hand.fingertips) or state.dropped:
      raise RuntimeError(f'The fixed grasp of the {self._object.shape} settled with '
                         f'{state.num_contacts} fingertips on it; expected all.')
    return _stack([_snapshot(physics, state)], attempts=1)


# The objects the scripted gait turns without dropping them.
ROUND_SHAPES = ('sphere', 'cylinder')


class GaitStates(_SettledGrasps):
  """States along the scripted finger gait (`dmgait.scripted_gait`).

  Not part of the paper's method: a reset distribution that puts the policy
  mid-gait (fingertips at every point of their strokes, some lifted and moving
  back), the way demonstration-state resets help exploration, without showing
  it any action. The states come from a few episodes of the scripted gait from
  the fixed grasp, each with Gaussian noise on its actions, kept while at least
  three fingertips hold the object. Round objects about z only, as the gait.
  """

  def __init__(self, hand, obj, axis, episodes=4, action_noise=0.1, seed=0):
    super().__init__(hand, obj, axis, settle_time=0.0)
    if obj.shape not in ROUND_SHAPES or not np.allclose(self._axis, (0.0, 0.0, 1.0)):
      raise ValueError(f'States of the scripted gait exist for the {", ".join(ROUND_SHAPES)} '
                       f'about z only; got the {obj.shape} about {self._axis}.')
    self._episodes = int(episodes)
    self._action_noise = float(action_noise)
    self._seed = int(seed)

  def _make_bank(self, physics, key):
    del physics, key  # A few seconds to build: no need for a file.
    # The gait drives a fixed-grasp environment of the same model.
    from dmgait import scripted_gait  # pylint: disable=g-import-not-at-top
    from dmgait.suite import hand as hand_domain  # pylint: disable=g-import-not-at-top
    env = hand_domain.gait(self._object.shape, self._axis, init='fixed')
    rows = []
    for _ in scripted_gait.noisy_episodes(env, self._episodes, self._action_noise,
                                          np.random.RandomState(self._seed)):
      state = env.task.grasp_state
      if state.num_contacts >= 3 and not state.dropped:
        rows.append(_snapshot(env.physics, state))
    env.close()
    if not rows:
      raise RuntimeError(f'The scripted gait never held the {self._object.shape}.')
    return _stack(rows, attempts=len(rows))


class ExploredGrasps(_SettledGrasps):
  """Held grasps found by a tree of random set-point moves grown from SGS grasps.

  Not part of the paper: the sampling-based exploration of the same lab's
  follow-up work, which gives RL a reset distribution of states that a search
  reached, here without any model of how to gait. Each expansion takes a node
  (mostly one whose turn about k is near a turn drawn from a little past the
  tree's range, so the tree grows along k), steers the set-points towards a
  random target for `steps` control steps within the task's action bounds, and
  keeps the end state if the fingertips alone hold the object with three or
  more of them. The object's pose is used only to choose which node to grow,
  as the reward uses its velocity. The bank is drawn evenly over the forward
  turn reached, so states past several regrasps are as common as near-root
  ones, and keeps those that stay held for `t_s`, settled, as SGS does.
  """

  def __init__(self, roots, expansions=30000, steps=10, bank_size=1000,
               action_scale=task_module.ACTION_SCALE, seed=0):
    """Initializes the search.

    Args:
      roots: the `StableGraspSampler` whose grasps the tree grows from.
      expansions: how many moves the search tries.
      steps: control steps per move.
      bank_size: at most this many explored states are banked.
      action_scale: the task's set-point change (rad) per control step.
      seed: the seed of the search.
    """
    super().__init__(roots._hand, roots._object, roots._axis, roots._settle_time)  # pylint: disable=protected-access
    if expansions < 1 or steps < 1 or bank_size < 1:
      raise ValueError(f'expansions, steps and bank_size must be at least 1; got '
                       f'{expansions}, {steps}, {bank_size}.')
    self._roots = roots
    self._search = dict(expansions=int(expansions), steps=int(steps),
                        bank_size=int(bank_size), action_scale=float(action_scale),
                        seed=int(seed))

  def _params(self):
    return dict(super()._params(), roots=self._roots._params(), **self._search)  # pylint: disable=protected-access

  def after_compile(self, physics, monitor):
    super().after_compile(physics, monitor)
    self._roots.after_compile(physics, monitor)

  def _make_bank(self, physics, key):
    roots = self._roots.ensure_bank(physics)
    return grasp_bank.load_or_build(
        self._roots.bank_path(key, 'explored_'), key, lambda: self._grow(physics, roots))

  def _grow(self, physics, roots):
    s = self._search
    rng = np.random.RandomState(s['seed'])
    low, high = physics.bind(self._hand.actuators).ctrlrange.T.copy()
    substeps = round(task_module.CONTROL_TIMESTEP / physics.timestep())
    axis = self._frame_rot @ self._axis  # The task axis in the world frame.
    quaternion = slice(self._object_qpos + 3, self._object_qpos + 7)
    rows = [dict(qpos=roots['qpos'][i], qvel=roots['qvel'][i], ctrl=roots['ctrl'][i],
                 contacts=roots['contacts'][i], turn=0.0) for i in range(len(roots['qpos']))]
    turns = np.zeros(len(rows))
    warnings = physics.data.ptr.warning
    diverged = lambda: sum(warnings[int(w)].number for w in _DIVERGED)
    for _ in range(s['expansions']):
      if rng.uniform() < 0.7:  # Grow along k; otherwise anywhere.
        goal = rng.uniform(turns.min() - 0.2, turns.max() + 0.5)
        near = np.argpartition(np.abs(turns - goal), min(20, len(turns) - 1))[:20]
        node = rows[rng.choice(near)]
      else:
        node = rows[rng.randint(len(rows))]
      _place(physics, node)
      setpoints = self._hand.joint_setpoints(physics)
      target = (rng.uniform(low, high) if rng.uniform() < 0.5 else
                np.clip(setpoints + rng.normal(0.0, 0.4, setpoints.shape), low, high))
      turn, divergences = node['turn'], diverged()
      for _ in range(s['steps']):
        action = np.clip((target - setpoints) / s['action_scale']
                         + rng.normal(0.0, 0.3, setpoints.shape), -1.0, 1.0)
        setpoints = np.clip(setpoints + s['action_scale'] * action, low, high)
        self._hand.set_joint_setpoints(physics, setpoints)
        previous = physics.data.qpos[quaternion].copy()
        mujoco.mj_step(physics.model.ptr, physics.data.ptr, substeps)
        turn += turn_about(axis, previous, physics.data.qpos[quaternion])
        state = self._monitor.read(physics)
        if state.dropped:
          break
      if state.held_by_fingertips and diverged() == divergences:  # MuJoCo resets a diverged state.
        rows.append(dict(_snapshot(physics, state), turn=turn))
        turns = np.append(turns, turn)
    return self._bank_of(physics, rows[len(roots['qpos']):], rng)

  def _bank_of(self, physics, rows, rng):
    """Up to `bank_size` stable states, drawn evenly over the forward turn.

    A state is stable, as an SGS grasp, if three or more fingertips alone
    still hold the object after `t_s` at its set-points; the settled state is kept.
    """
    forward = [row for row in rows if row['turn'] >= 0.0]
    turns = np.array([row['turn'] for row in forward])
    bins = np.minimum((turns / (turns.max(initial=0.0) + 1e-9) * 50).astype(int), 49)
    weights = 1.0 / np.bincount(bins, minlength=50)[bins]
    order = rng.choice(len(forward), len(forward), replace=False, p=weights / weights.sum())
    kept, tried = [], 0
    for index in order:
      row, tried = forward[index], tried + 1
      _place(physics, row)
      mujoco.mj_step(physics.model.ptr, physics.data.ptr,
                     round(self._settle_time / physics.timestep()))
      physics.forward()  # Sensors describe the settled state.
      state = self._monitor.read(physics)
      if state.held_by_fingertips:
        kept.append(dict(_snapshot(physics, state), turn=row['turn']))
        if len(kept) == self._search['bank_size']:
          break
    if not kept:
      raise RuntimeError(f'The search never held the {self._object.shape} while turning it.')
    return _stack(kept, attempts=tried)


class Mixture(composer.Initializer):
  """Draws each episode's initializer at random, with the given probabilities."""

  def __init__(self, initializers, probabilities):
    if len(initializers) != len(probabilities) or not np.isclose(sum(probabilities), 1):
      raise ValueError(f'Need one probability per initializer, summing to 1; got '
                       f'{probabilities} for {len(initializers)}.')
    self._initializers = tuple(initializers)
    self._probabilities = np.asarray(probabilities, float)

  @property
  def initializers(self):
    return self._initializers

  def after_compile(self, physics, monitor):
    for initializer in self._initializers:
      initializer.after_compile(physics, monitor)

  def __call__(self, physics, random_state):
    for initializer in self._initializers:  # All built at once, in a fixed order.
      initializer.ensure_bank(physics)
    index = random_state.choice(len(self._initializers), p=self._probabilities)
    self._initializers[index](physics, random_state)
