"""Loads a trained run (config.json and a checkpoint) into a deterministic actor."""

import json
import math
import pathlib

from agents.ppo import acting
from agents.ppo import checkpoints
from agents.ppo import config as config_module
from agents.ppo import normalization


# The task options training sets where the task's defaults are the paper's: a
# penalty on a drop, and wider SGS sectors (radians) that stagger the fingers.
TRAINING_TASK_KWARGS = dict(drop_penalty=50.0, sector=math.radians(120.0))
# Options of training episodes alone: an evaluation leaves them at the task's defaults.
TRAINING_ONLY = ('perturbation_force', 'perturbation_rate', 'sink_cost')


def training_task_kwargs(task_kwargs):
  """The task options a new run records: `task_kwargs` over `TRAINING_TASK_KWARGS`.

  Raises:
    ValueError: an unknown option or a bad value, as `suite.load` says.
  """
  from dmgait.suite import hand  # pylint: disable=g-import-not-at-top
  defaults = dict(TRAINING_TASK_KWARGS)
  if task_kwargs.get('init', 'sgs') != 'sgs':
    defaults = {k: v for k, v in defaults.items() if k not in hand.SGS_ONLY}
  return hand.recorded(hand.TaskOptions.of(dict(defaults, **task_kwargs)))


def task_kwargs(settings, init=None, **overrides):
  """`suite.load`'s task_kwargs for evaluating a run: its record without `TRAINING_ONLY`.

  `init`, where it is not the run's, starts episodes from those initial states
  as a new run would draw them.
  """
  from dmgait.suite import hand  # pylint: disable=g-import-not-at-top
  kwargs = {k: v for k, v in settings['task_kwargs'].items() if k not in TRAINING_ONLY}
  if init and init != kwargs['init']:
    kwargs = {k: v for k, v in kwargs.items() if k not in hand.SGS_ONLY}
    kwargs = training_task_kwargs(dict(kwargs, init=init))
  return dict(kwargs, **overrides)


# What shapes a run's networks and their inputs: a run can start from another's
# learner state only where these agree.
_NETWORK_SETTINGS = ('hidden_sizes', 'finger_shared', 'finger_index', 'privileged_value')


def check_same_networks(source, settings):
  """Raises ValueError unless `settings` build the networks of `source`'s (settings, config, saved)."""
  theirs, config, _ = source
  plain = lambda value: list(value) if isinstance(value, (list, tuple)) else value
  pairs = dict(observations=(theirs['task_kwargs']['observations'],
                            settings['task_kwargs']['observations']),
               **{key: (getattr(config, key), settings['ppo'][key]) for key in _NETWORK_SETTINGS})
  differ = [f'{key} {plain(a)} against {plain(b)}' for key, (a, b) in pairs.items()
            if plain(a) != plain(b)]
  if differ:
    raise ValueError(f'--init_from: the networks of its run ({theirs["task"]}) differ from '
                     'this run\'s: ' + '; '.join(differ))


def load_run(run_dir, checkpoint=None, missing_ok=False):
  """Returns (settings, PPOConfig, saved state) of a run, or raises CheckpointError.

  With `missing_ok` a run that has no checkpoint yet (it was stopped before
  its first) has saved state None.
  """
  run_dir = pathlib.Path(run_dir)
  if not run_dir.is_dir():
    raise checkpoints.CheckpointError(f'no run directory {run_dir}')
  try:
    settings = json.loads((run_dir / 'config.json').read_text())
    config = config_module.from_json(settings['ppo'])
  except FileNotFoundError:
    raise checkpoints.CheckpointError(f'{run_dir} has no config.json') from None
  except (ValueError, KeyError, TypeError) as e:
    raise checkpoints.CheckpointError(f'{run_dir}/config.json is corrupt ({e})') from None
  if checkpoint:
    saved = checkpoints.load(checkpoint)
  elif missing_ok and not checkpoints.list_checkpoints(run_dir / 'checkpoints'):
    saved = None
  else:
    saved = checkpoints.load_latest(run_dir / 'checkpoints')
  return settings, config, saved


def greedy_actor(config, saved, observation_keys, action_size):
  """An actor that takes the policy's mean action, with the run's normaliser."""
  learner = saved['learner']
  params = learner['state'][0]
  variables = dict(
      params=params,
      observation_statistics=normalization.RunningStatistics(
          *learner['observation_statistics']),
      return_statistics=normalization.RunningStatistics(*learner['return_statistics'])
      if config.normalize_values else None)
  actor = acting.PPOActor(config, observation_keys, action_size, acting.HeldVariables(variables),
                          seed=0, deterministic=True)
  actor.update()
  return actor
