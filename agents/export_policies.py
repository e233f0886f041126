"""Writes the shipped policies (`dmgait.policies`) from the committed runs.

    python agents/export_policies.py [--out dmgait/policies/shipped]

The ten axis policies from runs/gait_<object>_<axis>, and each object's
re-orientation pair from runs/reorient/<object>/pair.json: each run's mean
action and observation normaliser as one `.npz`, and `index.json` naming them.
"""

import json
import pathlib

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app
from absl import flags

from agents import sequencer
from agents.ppo import checkpoints
from agents.ppo import collection
from agents.ppo import loading
from agents.ppo import normalization
from dmgait import atomic
from dmgait import objects
from dmgait import policies

_OUT = flags.DEFINE_string('out', 'dmgait/policies/shipped', 'Directory to write them to.')
_AXES = ('z', 'x')


def shipped_runs():
  """{policy name: its run directory}."""
  runs = {f'gait_{shape}_{axis}': f'runs/gait_{shape}_{axis}'
          for shape in objects.SHAPES for axis in _AXES}
  for shape in objects.SHAPES:
    pair = sequencer.pair(shape)
    runs.update({f'reorient_{shape}/{axis}': pair[axis] for axis in _AXES})
  return runs


def file_name(run_dir):
  """The file of `run_dir`'s policy: runs/reorient/cube/z's is reorient_cube_z.npz."""
  return run_dir.removeprefix('runs/').replace('/', '_') + '.npz'


def export(run_dir):
  """The `.npz` bytes of `run_dir`'s greedy policy."""
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  settings, config, saved = loading.load_run(run_dir)
  task_kwargs = loading.task_kwargs(settings)
  env = suite.load('hand', settings['task'], task_kwargs=task_kwargs)
  try:
    keys = collection.observation_keys(env)
    size = collection.flat_size(env, keys)
  finally:
    env.close()
  learner = saved['learner']
  statistics = normalization.RunningStatistics(
      *learner['observation_statistics']).head(size)
  params = {module: values for module, values in learner['state'][0].items()
            if not module.startswith('value')}  # Acting needs the policy alone.
  metadata = dict(task=settings['task'], task_kwargs=task_kwargs, observation_keys=list(keys),
                  finger_shared=config.finger_shared, finger_index=config.finger_index,
                  clip=config.observation_clip, run=str(run_dir),
                  env_steps=int(saved['env_steps']))
  return policies.to_bytes(metadata, params, statistics.mean, statistics.std)


def main(argv):
  del argv  # Unused.
  out = pathlib.Path(_OUT.value)
  out.mkdir(parents=True, exist_ok=True)
  try:
    runs = shipped_runs()
    for run in sorted(set(runs.values())):
      atomic.write_bytes(out / file_name(run), export(run))
  except (checkpoints.CheckpointError, ValueError) as e:
    cli.fail(e)
  index = {name: file_name(run) for name, run in runs.items()}
  atomic.write_bytes(out / 'index.json', (json.dumps(index, indent=1, sort_keys=True) + '\n').encode())
  print(f'{len(runs)} policies from {len(set(runs.values()))} runs in {out}')


if __name__ == '__main__':
  app.run(main)
