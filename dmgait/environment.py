"""A composer Environment that runs a control step's physics in three MuJoCo calls.

Composer steps the physics one timestep at a time, so that substep hooks and
per-substep observation updates can run between them. dmgait tasks use
neither, so the physics steps of a control step (5 of 10 ms by default) go to
MuJoCo at once, as dm_control's own `Physics.step` orders them: `mj_step2`
finishes the first step from the position and velocity stages computed at
the end of the last control step, `mj_step` runs the rest with sensors off,
and one `mj_forward` evaluates the sensors at the new state. (The reset's
forward runs with actuation off, so the first step of an episode is a whole
`mj_step`.) So every reading (touch, contacts, the object's velocity, the
joints) describes the end of the control step, as the policy and reward assume; the trajectory
is that of plain `mj_step` calls, bit for bit. Like dm_control's step, it
needs `physics.forward()` after state is set by hand between steps. The
Python cost per control step is paid once, and MuJoCo's warning counters are
read directly instead of through dm_control's `check_invalid_state`, which it
calls only when they changed (`python -m dmgait.benchmark`).

Composer's observation updater keeps a buffer and an update schedule per
observable, for delayed, aggregated or multi-step observations. When every
enabled observable is read once per control step, undelayed (dmgait's are),
the updater here skips them and reads each observable once, when the step's
observation is asked for; otherwise it is composer's updater unchanged.
"""

from dm_control import composer
from dm_control.composer import observation
from dm_control.rl import control
import mujoco
import numpy as np

_SENSORS_OFF = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
# The updater is told of two substeps and updated twice per control step: at
# one substep its schedule planning leaves its fast path.
_UPDATER_STEPS = 2


def step_physics(model, data, steps, stages_current):
  """Runs `steps` physics steps, then evaluates every sensor at the new state.

  `stages_current`: whether the position and velocity stages of `data` are
  those of its state (as after this function), so the first step need only
  finish with `mj_step2`.
  """
  options = model.opt
  options.disableflags |= _SENSORS_OFF
  try:
    (mujoco.mj_step2 if stages_current else mujoco.mj_step)(model, data)
    if steps > 1:
      mujoco.mj_step(model, data, steps - 1)
  finally:
    options.disableflags &= ~_SENSORS_OFF
  mujoco.mj_forward(model, data)


class _Updater(observation.Updater):
  """composer's `Updater`, reading plain observables directly."""

  def reset(self, physics, random_state):
    super().reset(physics, random_state)
    self._direct = (not self._is_nested and self._strip_singleton_buffer_dim and all(
        enabled.update_interval == 1 and enabled.delay == 0
        and enabled.buffer_size == 1 and enabled.observable.aggregator is None
        for enabled in self._enabled_list))
    self._reads = [(name, enabled.observation_callable, enabled.buffer.dtype)
                   for name, enabled in self._enabled_structure.items()
                   ] if self._direct else []
    self._stepped = False  # The reset's observation is in the buffers.

  def prepare_for_next_control_step(self):
    if not self._direct:
      super().prepare_for_next_control_step()

  def update(self):
    if self._direct:
      self._stepped = True
    else:
      super().update()

  def get_observation(self):
    if not (self._direct and self._stepped):
      return super().get_observation()
    return type(self._enabled_structure)(
        (name, np.array(read(), dtype)) for name, read, dtype in self._reads)


class Environment(composer.Environment):
  """`composer.Environment` with batched physics substeps.

  With `raise_exception_on_physics_error=False` (composer's option) a
  divergence ends the episode (reward 0, discount 0) instead of raising, and
  `physics_diverged` says so until the next reset.

  Raises:
    ValueError: at construction, if the task or an entity has a substep hook.
  """

  def __init__(self, task, *args, **kwargs):
    owners = [(task, composer.Task)] + [
        (entity, composer.Entity) for entity in task.root_entity.iter_entities()]
    for owner, base in owners:
      for hook in ('before_substep', 'after_substep'):
        if getattr(type(owner), hook) is not getattr(base, hook):
          raise ValueError(f'{type(owner).__name__} overrides {hook}; batched '
                           'substeps would skip it. Use composer.Environment.')
    self._stages_current = self.physics_diverged = False
    super().__init__(task, *args, **kwargs)

  def _recompile_physics_and_update_observables(self):
    super()._recompile_physics_and_update_observables()
    self._physics_steps_per_control_step = self._n_sub_steps
    self._n_sub_steps = 1
    # Looked up once per compiled model, not once per step.
    self._model, self._data = self._physics.model.ptr, self._physics.data.ptr
    self._warnings = self._data.warning.number  # A live view of MuJoCo's counters.

  def reset(self):
    self._stages_current = False
    self.physics_diverged = False
    return super().reset()

  def close(self):
    self._model = self._data = self._warnings = None
    super().close()

  def _make_observation_updater(self):
    pad = (self._delayed_observation_padding ==
           composer.ObservationPadding.INITIAL_VALUE)
    return _Updater(self._task.observables, _UPDATER_STEPS,
                               self._strip_singleton_obs_buffer_dim, pad)

  @property
  def physics_stages_current(self):
    """Whether the next step may start from the last one's forward (not after a reset)."""
    return self._stages_current

  def _substep(self, action):
    before = self._warnings.tolist()
    step_physics(self._model, self._data, self._physics_steps_per_control_step,
                 self._stages_current)
    self._stages_current = True
    after = self._warnings.tolist()
    if after != before:
      # A divergence (or another MuJoCo warning): replay the counts under
      # dm_control's check, which raises PhysicsError or logs as it always does.
      self._warnings[:] = before
      try:
        with self._physics.check_invalid_state():
          self._warnings[:] = after
      except control.PhysicsError:
        self.physics_diverged = True
        raise
    self._observation_updater.update()
