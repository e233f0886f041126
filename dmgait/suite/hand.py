"""The `hand` domain: finger-gaiting tasks for every object and axis of the hand."""

import collections
import dataclasses
import math

from dm_control.utils import containers
import numpy as np

from dmgait import environment
from dmgait import hand as hand_module
from dmgait import hand_orientation as hand_orientation_module
from dmgait import initializers
from dmgait import mixture as mixture_module
from dmgait import objects
from dmgait import randomization as randomization_module
from dmgait import reorientation
from dmgait import task as task_module

SUITE = containers.TaggedTasks()

AXES = collections.OrderedDict(
    x=(1.0, 0.0, 0.0), y=(0.0, 1.0, 0.0), z=(0.0, 0.0, 1.0))
INITIALIZERS = ('sgs', 'fixed')
NOISE_KEYS = ('q', 'q_d', 'c', 't_n')
SGS_ONLY = ('bank_size', 'cache_dir', 'sector')  # Options of the sampler alone.
REORIENT_ONLY = ('targets', 'tolerance', 'settled_speed', 'consecutive')


@dataclasses.dataclass(frozen=True)
class TaskOptions:
  """Every option of a hand task (`suite.load`'s `task_kwargs`), checked here.

  Attributes:
    init: 'sgs' (Stable Grasp Sampling, the default) or 'fixed' (all five fingertips).
    observations: the components the policy sees, of q, q_d, c, t_n, n_hat (eq. 1) and g
      (gravity's direction in the hand frame); default those of eq. 1.
    noise: Gaussian observation noise, {q (rad), q_d (rad), c (m), t_n (relative): std}; none.
    perturbation_force: a random force on the object (N); default 0, none.
    perturbation_rate: how often the force is redrawn (Hz); default 10.
    drop_penalty: subtracted from the reward of the step that drops the object; default 0, eq. 2.
    sink_cost: reward lost per step per metre the object is below the grasp centre; default 0.
    action_scale: set-point change (rad) per control step at action 1; default 0.05.
    log_observables: add the reward's inputs and the object's state to the observation; False.
    random: seed or `np.random.RandomState` of every episode's random choices; default None.
    physics: `task.PhysicsOptions`, or a dict of some of its fields; default `task.PHYSICS`.
    settle_time: how long (s) a grasp settles before it is kept; default 0.5.
    bank_size: with sgs, how many grasps the bank holds; default 1000.
    cache_dir: with sgs, where banks are kept; default grasps/ in $DMGAIT_CACHE or ~/.cache/dmgait.
    sector: with sgs, each finger's sector of the annulus (rad); default 40 degrees.
    targets: the reorient tasks' target orientations, one of `reorientation.TARGETS`; 'uniform'.
    tolerance: the reorient tasks' success: within this angle (rad) of the target; 0.4.
    settled_speed: the reorient tasks' success also needs the object's angular speed under
      this (rad/s); default None, any speed.
    consecutive: the reorient tasks: a new target after each success, until a drop, a goal
      not reached in `reorientation.GOAL_TIME_LIMIT` or `reorientation.MAX_SUCCESSES`; False.
    hand_orientation: 'up' (the default), 'sideways', 'down', 'random' (each episode), or the
      hand's turn in the world as a rotation matrix or quaternion (`dmgait.hand_orientation`).
    randomization: the physics drawn each episode: None (nominal, the default), 'train',
      'held_out', or {parameter: [low, high]} (`dmgait.randomization`).
  """
  init: str = 'sgs'
  observations: tuple = task_module.DEFAULT_OBSERVATIONS
  noise: dict = dataclasses.field(default_factory=dict)
  perturbation_force: float = 0.0
  perturbation_rate: float = 10.0
  drop_penalty: float = 0.0
  sink_cost: float = 0.0
  action_scale: float = task_module.ACTION_SCALE
  log_observables: bool = False
  random: object = None
  physics: object = None
  settle_time: float = None
  bank_size: int = None
  cache_dir: str = None
  sector: float = None
  targets: str = None
  tolerance: float = None
  settled_speed: float = None
  consecutive: bool = None
  hand_orientation: object = 'up'
  randomization: object = None

  @classmethod
  def of(cls, task_kwargs):
    """The options of `task_kwargs`; ValueError names any unknown ones."""
    names = [field.name for field in dataclasses.fields(cls)]
    unknown = set(task_kwargs) - set(names)
    if unknown:
      raise ValueError(f'Unknown task_kwargs {sorted(unknown)}; allowed: {", ".join(names)}.')
    return cls(**task_kwargs)

  def __post_init__(self):
    if self.init not in INITIALIZERS:
      raise ValueError(f'Unknown init {self.init!r}; allowed: {", ".join(INITIALIZERS)}.')
    observations = ((self.observations,) if isinstance(self.observations, str)
                    else tuple(self.observations))
    object.__setattr__(self, 'observations', observations)
    unknown = set(observations) - set(task_module.OBSERVATION_COMPONENTS)
    if unknown or not observations:
      raise ValueError(
          f'Unknown or empty observations {sorted(unknown) or observations}; allowed: any '
          f'non-empty subset of {", ".join(task_module.OBSERVATION_COMPONENTS)}.')
    noise = dict(self.noise or {})
    object.__setattr__(self, 'noise', noise)
    unknown = set(noise) - set(NOISE_KEYS)
    if unknown:
      raise ValueError(f'Unknown noise {sorted(unknown)}; allowed: {", ".join(NOISE_KEYS)}.')
    if any(not np.isfinite(v) or v < 0 for v in noise.values()):
      raise ValueError(f'Noise scales must be finite and >= 0, got {noise}.')
    if not self.drop_penalty >= 0:
      raise ValueError(f'drop_penalty must be >= 0, got {self.drop_penalty}.')
    if not self.sink_cost >= 0:
      raise ValueError(f'sink_cost must be >= 0, got {self.sink_cost}.')
    if not self.action_scale > 0:
      raise ValueError(f'action_scale must be > 0 (rad per control step), '
                       f'got {self.action_scale}.')
    if not (self.perturbation_force >= 0 and self.perturbation_rate > 0):
      raise ValueError('perturbation_force must be >= 0 and perturbation_rate > 0, '
                       f'got {self.perturbation_force} and {self.perturbation_rate}.')
    if self.settle_time is not None and not self.settle_time > 0:
      raise ValueError(f'settle_time must be > 0 (s), got {self.settle_time}.')
    sgs_only = [name for name in SGS_ONLY if getattr(self, name) is not None]
    if self.init == 'fixed' and sgs_only:
      raise ValueError(f'{", ".join(sgs_only)}: not options for init=\'fixed\', which '
                       'takes settle_time only (bank_size, cache_dir and sector are SGS\'s).')
    if self.bank_size is not None and self.bank_size < 1:
      raise ValueError(f'bank_size must be at least 1, got {self.bank_size}.')
    if self.sector is not None and not self.sector > 0:
      raise ValueError(f'sector must be > 0 (rad), got {self.sector}.')
    if self.targets is not None and self.targets not in reorientation.TARGETS:
      raise ValueError(f'Unknown targets {self.targets!r}; allowed: '
                       f'{", ".join(reorientation.TARGETS)}.')
    if self.tolerance is not None and not 0 < self.tolerance < math.pi:
      raise ValueError(f'tolerance must be an angle in (0, pi) rad, got {self.tolerance}.')
    if self.settled_speed is not None and not self.settled_speed > 0:
      raise ValueError(f'settled_speed must be > 0 (rad/s), got {self.settled_speed}.')
    object.__setattr__(self, 'physics', task_module.PhysicsOptions.of(self.physics))
    object.__setattr__(self, 'hand_orientation',
                       hand_orientation_module.checked(self.hand_orientation))
    object.__setattr__(self, 'randomization', randomization_module.checked(self.randomization))


TASK_OPTIONS = tuple(field.name for field in dataclasses.fields(TaskOptions))
# Options of one process, not of the task: a run's record leaves them out.
UNRECORDED = ('random', 'log_observables', 'cache_dir')


def recorded(options):
  """`options` (a `TaskOptions`) as the JSON a run records; `TaskOptions.of` takes it back.

  A named randomisation is recorded as its ranges, so that a run keeps what it
  trained on if the names' ranges change.
  """
  values = {name: getattr(options, name) for name in TASK_OPTIONS if name not in UNRECORDED}
  ranges = randomization_module.ranges_of(options.randomization)
  return dict(values, observations=list(options.observations),
              physics=dataclasses.asdict(options.physics),
              randomization={k: list(v) for k, v in ranges.items()} or None)


def _entities(shape, axis, options):
  """The hand, the object and the initializer of grasps about `axis`."""
  noise = options.noise
  hand = hand_module.Hand(
      joint_position_noise=noise.get('q', 0.0),
      joint_setpoint_noise=noise.get('q_d', 0.0),
      contact_position_noise=noise.get('c', 0.0),
      contact_force_noise=noise.get('t_n', 0.0))
  obj = objects.Object(shape)
  given = {name: getattr(options, name) for name in ('settle_time',) + SGS_ONLY
           if getattr(options, name) is not None}
  if options.init == 'sgs':
    initializer = initializers.StableGraspSampler(hand, obj, axis, **given)
  else:
    initializer = initializers.FixedGrasp(hand, obj, axis, **given)
  return hand, obj, initializer


def _task_arguments(options):
  """The options every hand task takes, as `task.Gait` names them."""
  return dict(observations=options.observations, action_scale=options.action_scale,
              perturbation_force=options.perturbation_force,
              perturbation_rate=options.perturbation_rate, drop_penalty=options.drop_penalty,
              sink_cost=options.sink_cost,
              log_observables=options.log_observables, physics=options.physics,
              hand_orientation=options.hand_orientation, randomization=options.randomization)


def _environment(task, options, time_limit, environment_kwargs):
  kwargs = dict(time_limit=time_limit, random_state=options.random,
                strip_singleton_obs_buffer_dim=True,
                recompile_mjcf_every_episode=False)
  kwargs.update(environment_kwargs or {})
  return environment.Environment(task, **kwargs)


def gait(shape, axis, environment_kwargs=None, **task_kwargs):
  """Builds the environment that turns `shape` about `axis` (any unit 3-vector).

  Args:
    shape: one of `objects.ALL_SHAPES`.
    axis: the rotation axis k in the hand frame.
    environment_kwargs: keyword arguments of `composer.Environment`.
    **task_kwargs: the fields of `TaskOptions`.

  Returns:
    A `dmgait.environment.Environment`.

  Raises:
    ValueError: an unknown option or a bad value, saying what is allowed.
  """
  options = TaskOptions.of(task_kwargs)
  given = [name for name in REORIENT_ONLY if getattr(options, name) is not None]
  if given:
    raise ValueError(f'{", ".join(given)}: options of the reorient tasks, not of the gait tasks.')
  hand, obj, initializer = _entities(shape, axis, options)
  task = task_module.Gait(hand, obj, axis, initializer, **_task_arguments(options))
  return _environment(task, options, task_module.TIME_LIMIT, environment_kwargs)


def reorient(shape, environment_kwargs=None, **task_kwargs):
  """Builds the environment that turns `shape` to a target orientation (`reorientation`).

  Episodes start from grasps about the hand's z axis and last up to
  `reorientation.TIME_LIMIT`; arguments and errors as `gait`'s.
  """
  options = TaskOptions.of(task_kwargs)
  hand, obj, initializer = _entities(shape, AXES['z'], options)
  goals = {name: getattr(options, name) for name in REORIENT_ONLY
           if getattr(options, name) is not None}
  task = reorientation.Reorient(hand, obj, initializer, **goals,
                                **_task_arguments(options))
  # Consecutive goals end the episode themselves (a drop, a goal's time, the most goals).
  time_limit = float('inf') if options.consecutive else reorientation.TIME_LIMIT
  return _environment(task, options, time_limit, environment_kwargs)


def mixture(shapes, axis, environment_kwargs=None, **task_kwargs):
  """Builds one environment over `shapes` about `axis`: each episode a shape drawn anew.

  Arguments as `gait`'s; the episodes' shapes and all else flow from `random`
  (`dmgait.mixture`).

  Raises:
    ValueError: an unknown option or a bad value, saying what is allowed.
  """
  options = TaskOptions.of(task_kwargs)
  state = mixture_module.random_state_of(options.random)
  environments = [gait(shape, axis, environment_kwargs, **dict(task_kwargs, random=state))
                  for shape in shapes]
  return mixture_module.ShapeMixture(environments, shapes, state)


def _register(shape, axis_name):
  def make(environment_kwargs=None, **task_kwargs):
    return gait(shape, AXES[axis_name], environment_kwargs=environment_kwargs,
                **task_kwargs)
  make.__name__ = f'gait_{shape}_{axis_name}'
  make.__doc__ = f'Turn the {shape} about the hand\'s {axis_name} axis.'
  tags = ('z_axis',) if axis_name == 'z' else ('pivoting',)
  SUITE.add(*tags)(make)


def _register_reorient(shape):
  def make(environment_kwargs=None, **task_kwargs):
    return reorient(shape, environment_kwargs=environment_kwargs, **task_kwargs)
  make.__name__ = f'reorient_{shape}'
  make.__doc__ = f'Turn the {shape} to a target orientation in the hand.'
  SUITE.add('reorient')(make)


for _shape in objects.SHAPES:
  for _axis in AXES:
    _register(_shape, _axis)
  _register_reorient(_shape)
# The tasks of the paper's objects, whose grasp banks ship with the package.
PAPER_TASKS = tuple(f'gait_{shape}_{axis}' for shape in objects.SHAPES for axis in AXES) + tuple(
    f'reorient_{shape}' for shape in objects.SHAPES)


def _register_training_shapes():
  def make(environment_kwargs=None, **task_kwargs):
    return mixture(TRAINING_SHAPES, AXES['z'], environment_kwargs=environment_kwargs,
                   **task_kwargs)
  make.__name__ = 'gait_training_shapes_z'
  make.__doc__ = 'Turn a shape drawn each episode from TRAINING_SHAPES about the hand\'s z axis.'
  SUITE.add('z_axis')(make)


# The shapes a generalist trains on: the paper's five and the novel ones not held out.
TRAINING_SHAPES = objects.SHAPES + objects.TRAINING
_register_training_shapes()
# The held-out novel shapes, about z: what a policy is judged on and never trained on.
HELD_OUT_TASKS = tuple(f'gait_{shape}_z' for shape in objects.HELD_OUT)
for _shape in objects.HELD_OUT:
  _register(_shape, 'z')
