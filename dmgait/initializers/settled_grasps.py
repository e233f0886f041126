"""The base of the initial-state distributions: a set of settled grasps to reset to."""

from dm_control import composer
import mujoco
import numpy as np

from dmgait import geometry
from dmgait import grasp_bank
from dmgait import inverse_kinematics
from dmgait import task as task_module

# Bump when the sampling code changes, so banks on disk are rebuilt.
_ALGORITHM_VERSION = 1
# Objects' geoms alone are in geom group 2 (xml/objects/common.xml).
_OBJECT_GROUP = np.array([0, 0, 1, 0, 0, 0], np.uint8)
_RAY_NUDGES = np.concatenate([np.zeros((1, 3)), 1e-6 * np.eye(3)])


class SettledGrasps(composer.Initializer):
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
  def bank_key(self):
    """The key of the bank in use (`grasp_bank.model_key`), None before the first reset."""
    return self._bank_key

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
    data.qpos[start + 3:start + 7] = geometry.mul_quat(self._frame_quat, object_quaternion)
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
      physics.data.qpos[self._object_qpos + 3:self._object_qpos + 7] = geometry.mul_quat(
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

  def resettle(self, physics, random_state, tries=10):
    """Restores a banked grasp and settles it again, under the model's gravity now.

    For an episode whose gravity is not its bank's (a hand turned at random):
    a grasp that this gravity pulls out of the fingers within `settle_time` is
    drawn again, up to `tries` times. Returns the settled `grasp.GraspState`.
    """
    for _ in range(tries):
      self(physics, random_state)
      physics.step(round(self._settle_time / physics.timestep()))
      physics.forward()
      state = self._monitor.read(physics)
      if state.num_contacts >= self.min_contacts and not state.dropped:
        break
    physics.data.time = 0.0  # The episode starts once the grasp has settled.
    return state

  @property
  def min_contacts(self):
    """The fewest fingertips on the object of a grasp that holds."""
    return 2

  def restore(self, physics, index):
    """Puts the simulation in banked grasp `index`."""
    place(physics, {name: self._bank[name][index] for name in ('qpos', 'qvel', 'ctrl')})
    physics.forward()


def place(physics, row):
  """Sets the state of a bank row (a snapshot); derived quantities are not updated."""
  physics.data.qpos[:], physics.data.qvel[:], physics.data.ctrl[:] = (
      row['qpos'], row['qvel'], row['ctrl'])


def snapshot(physics, state):
  return dict(qpos=physics.data.qpos.copy(), qvel=physics.data.qvel.copy(),
              ctrl=physics.data.ctrl.copy(), contacts=state.num_contacts)


def stack(rows, attempts):
  bank = {name: np.stack([row[name] for row in rows]) for name in rows[0]}
  bank['attempts'] = attempts
  return bank
