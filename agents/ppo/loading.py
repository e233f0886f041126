"""Loads a trained run (config.json and a checkpoint) into a deterministic actor."""

import dataclasses
import json
import math
import pathlib

from agents.ppo import acting
from agents.ppo import checkpoints
from agents.ppo import config as config_module
from agents.ppo import normalization
from dmgait import task as task_module


# Runs from before config.json recorded the physics trained with MuJoCo's
# defaults (2 ms steps).
PHYSICS_UNRECORDED = dataclasses.asdict(task_module.PhysicsOptions())


def task_kwargs(settings, init=None, **overrides):
  """The task options a run trained with (`init` another initial state)."""
  init = init or settings['init']
  kwargs = dict(init=init, observations=tuple(settings['observations']),
                drop_penalty=settings.get('drop_penalty', 0.0),
                physics=settings.get('physics', PHYSICS_UNRECORDED))
  if 'action_scale' in settings:  # Older runs used the default.
    kwargs['action_scale'] = settings['action_scale']
  if init == 'sgs' and 'sgs_sector_deg' in settings:  # Older runs used the default.
    kwargs['sector'] = math.radians(settings['sgs_sector_deg'])
  return dict(kwargs, **overrides)


def training_task_kwargs(settings, **overrides):
  """The task options of a run's training episodes: its evaluation's, and its disturbances."""
  return task_kwargs(settings, perturbation_force=settings.get('perturbation_force', 0.0),
                     sink_cost=settings.get('sink_cost', 0.0),
                     **overrides)


# What shapes a run's networks and their inputs: a run can start from another's
# learner state only where these agree.
_NETWORK_SETTINGS = ('hidden_sizes', 'finger_shared', 'finger_index', 'privileged_value')


def check_same_networks(source, settings):
  """Raises ValueError unless `settings` build the networks of `source`'s (settings, config, saved)."""
  theirs, config, _ = source
  plain = lambda value: list(value) if isinstance(value, (list, tuple)) else value
  pairs = dict(observations=(theirs['observations'], settings['observations']),
               **{key: (getattr(config, key), settings['ppo'][key]) for key in _NETWORK_SETTINGS})
  differ = [f'{key} {plain(a)} against {plain(b)}' for key, (a, b) in pairs.items()
            if plain(a) != plain(b)]
  if differ:
    raise ValueError(f'--init_from: the networks of its run ({theirs["task"]}) differ from '
                     'this run\'s: ' + '; '.join(differ))


# Run settings that runs before commit 6b321f9 may record, with the values
# that left them off (the code of those options is at commit e3f6785).
_RETIRED_SETTINGS = dict(gait_fraction=0.0, explored_fraction=0.0)


def retired_options(settings):
  """The retired options a run's settings turned on (it cannot be resumed)."""
  used = [k for k, off in _RETIRED_SETTINGS.items() if settings.get(k, off) != off]
  used += [k for k, off in config_module.RETIRED.items()
           if off is not None and settings['ppo'].get(k, off) != off]
  if settings.get('clone', {}).get('episodes'):
    used.append('clone_episodes')
  return used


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
