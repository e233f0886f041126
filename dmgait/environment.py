"""A composer Environment that runs a control step's physics in one `mj_step` call.

Composer steps the physics one timestep at a time, so that substep hooks and
per-substep observation updates can run between them. dmgait tasks use
neither, so the 25 physics steps of a control step go to MuJoCo in one call,
with sensors off, and one `mj_forward` then brings every reading (contacts,
their forces, the touch and grasp sensors) to the state the agent observes.
The Python cost per control step is paid once (`python -m dmgait.benchmark`).
"""

from dm_control import composer
from dm_control.composer import observation
import mujoco

_SENSORS_OFF = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
# The updater is told of two substeps and updated twice per control step: at
# one substep its schedule planning leaves its fast path.
_UPDATER_STEPS = 2


class Environment(composer.Environment):
  """`composer.Environment` with batched physics substeps.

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
    super().__init__(task, *args, **kwargs)

  def _recompile_physics_and_update_observables(self):
    super()._recompile_physics_and_update_observables()
    self._physics_steps_per_control_step = self._n_sub_steps
    self._n_sub_steps = 1

  def _make_observation_updater(self):
    pad = (self._delayed_observation_padding ==
           composer.ObservationPadding.INITIAL_VALUE)
    return observation.Updater(self._task.observables, _UPDATER_STEPS,
                               self._strip_singleton_obs_buffer_dim, pad)

  def _substep(self, action):
    model, data = self._physics.model.ptr, self._physics.data.ptr
    with self._physics.check_invalid_state():
      model.opt.disableflags |= _SENSORS_OFF
      try:
        mujoco.mj_step(model, data, self._physics_steps_per_control_step)
      finally:
        model.opt.disableflags &= ~_SENSORS_OFF
      mujoco.mj_forward(model, data)
    self._observation_updater.update()
