"""The `hand` domain: finger-gaiting tasks for every object and axis of the hand."""

import collections

from dm_control.utils import containers
import numpy as np

from dmgait import environment
from dmgait import hand as hand_module
from dmgait import initializers
from dmgait import objects
from dmgait import task as task_module

SUITE = containers.TaggedTasks()

AXES = collections.OrderedDict(
    x=(1.0, 0.0, 0.0), y=(0.0, 1.0, 0.0), z=(0.0, 0.0, 1.0))
INITIALIZERS = ('sgs', 'fixed')
NOISE_KEYS = ('q', 'q_d', 'c', 't_n')
_SGS_OPTIONS = ('bank_size', 'cache_dir', 'settle_time', 'sector')
TASK_OPTIONS = ('init', 'observations', 'noise', 'perturbation_force',
                'perturbation_rate', 'drop_penalty', 'action_scale',
                'log_observables', 'random', 'physics') + _SGS_OPTIONS


def gait(shape, axis, init='sgs', observations=tuple(task_module.OBSERVATION_COMPONENTS),
         noise=None, perturbation_force=0.0, perturbation_rate=10.0,
         drop_penalty=0.0, action_scale=task_module.ACTION_SCALE,
         log_observables=False, random=None, physics=None,
         environment_kwargs=None, **sgs_options):
  """Builds the environment that turns `shape` about `axis` (any unit 3-vector).

  Args:
    shape: one of `objects.SHAPES`.
    axis: the rotation axis k in the hand frame.
    init: 'sgs' (Stable Grasp Sampling) or 'fixed' (all five fingertips).
    observations: the components of eq. 1 the policy sees, a non-empty subset
      of q, q_d, c, t_n, n_hat.
    noise: observation noise, a dict with any of q (rad), q_d (rad), c (m) and
      t_n (relative) as keys and Gaussian standard deviations as values.
    perturbation_force: random force on the object (N); 0 for none.
    perturbation_rate: how often the force is redrawn (Hz).
    drop_penalty: subtracted from the reward of the step that drops the object;
      0 (the default) is the paper's eq. 2.
    action_scale: set-point change (rad) per control step at action 1.
    log_observables: add the reward's inputs and the object's state to the
      observation, for logging.
    random: seed or `np.random.RandomState` of every episode's random choices.
    physics: the step and solver settings, `task.PhysicsOptions` or a dict of
      some of their fields; None for the default, `task.PHYSICS`.
    environment_kwargs: keyword arguments of `composer.Environment`.
    **sgs_options: `bank_size`, `cache_dir`, `settle_time`, `sector` of the
      sampler (`initializers.StableGraspSampler`).

  Returns:
    A `dmgait.environment.Environment`.
  """
  if init not in INITIALIZERS:
    raise ValueError(f'Unknown init {init!r}; allowed: {", ".join(INITIALIZERS)}.')
  noise = dict(noise or {})
  unknown = set(noise) - set(NOISE_KEYS)
  if unknown:
    raise ValueError(f'Unknown noise {sorted(unknown)}; allowed: {", ".join(NOISE_KEYS)}.')
  if any(not np.isfinite(v) or v < 0 for v in noise.values()):
    raise ValueError(f'Noise scales must be finite and >= 0, got {noise}.')
  unknown = set(sgs_options) - set(_SGS_OPTIONS)
  if unknown or (init == 'fixed' and set(sgs_options) - {'settle_time'}):
    raise ValueError(
        f'Unknown task options {sorted(unknown or sgs_options)} for init={init!r}; '
        f'allowed: {", ".join(TASK_OPTIONS)} (bank_size, cache_dir and sector with sgs).')
  if isinstance(observations, str):
    observations = (observations,)
  hand = hand_module.Hand(
      joint_position_noise=noise.get('q', 0.0),
      joint_setpoint_noise=noise.get('q_d', 0.0),
      contact_position_noise=noise.get('c', 0.0),
      contact_force_noise=noise.get('t_n', 0.0))
  obj = objects.Object(shape)
  if init == 'sgs':
    initializer = initializers.StableGraspSampler(hand, obj, axis, **sgs_options)
  else:
    initializer = initializers.FixedGrasp(hand, obj, axis, **sgs_options)
  task = task_module.Gait(
      hand, obj, axis, initializer, observations=tuple(observations),
      action_scale=action_scale, perturbation_force=perturbation_force,
      perturbation_rate=perturbation_rate, drop_penalty=drop_penalty,
      log_observables=log_observables, physics=physics)
  kwargs = dict(time_limit=task_module.TIME_LIMIT, random_state=random,
                strip_singleton_obs_buffer_dim=True,
                recompile_mjcf_every_episode=False)
  kwargs.update(environment_kwargs or {})
  return environment.Environment(task, **kwargs)


def _register(shape, axis_name):
  def make(environment_kwargs=None, **task_kwargs):
    return gait(shape, AXES[axis_name], environment_kwargs=environment_kwargs,
                **task_kwargs)
  make.__name__ = f'gait_{shape}_{axis_name}'
  make.__doc__ = f'Turn the {shape} about the hand\'s {axis_name} axis.'
  tags = ('z_axis',) if axis_name == 'z' else ('pivoting',)
  SUITE.add(*tags)(make)


for _shape in objects.SHAPES:
  for _axis in AXES:
    _register(_shape, _axis)
