"""Records the grasps an axis policy hands over, as a bank for `init='recorded'`.

    python agents/record_handovers.py --object cube

Runs the greedy policy of `--run` (default `runs/gait_<object>_z`) from its own
SGS starts for a random time of up to `--max_seconds`, then, as
`agents/sequencer.py` does before a switch of axis, until four fingertips hold
(for a second at most), and keeps the state if the object is still held. The
bank (`--out`) is what a re-orientation hands the next policy; a policy trains
from it with `run_ppo.py --init recorded --recorded_grasps <bank>`.
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))

# First: it sets the process's defaults for MuJoCo and JAX.
from agents import cli  # pylint: disable=g-import-not-at-top,g-bad-import-order
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import numpy as np
import tqdm

from agents import sequencer
from agents.ppo import checkpoints
from agents.ppo import loading
from dmgait import grasp_bank
from dmgait import objects
from dmgait import task as task_module
from dmgait.initializers import recorded_grasps
from dmgait.initializers import settled_grasps

_OBJECT = flags.DEFINE_enum('object', 'cube', list(objects.SHAPES), 'The object.')
_RUN = flags.DEFINE_string('run', None, 'The policy that hands the grasps over; default runs/gait_<object>_z.')
_GRASPS = flags.DEFINE_integer('grasps', 1000, 'States to record.', lower_bound=1)
_MAX_SECONDS = flags.DEFINE_float('max_seconds', 8.0, 'Longest the policy runs before a state is taken (uniform from 0).', lower_bound=0.0)
_SEED = flags.DEFINE_integer('seed', 0, 'Seed of the starts and the times.')
_OUT = flags.DEFINE_string('out', None, 'The bank file; default runs/handovers/<object>_from_<run>.npz.')


def record(env, actor, count, max_seconds, rng):
  """`count` held states, each after the actor has run a random time from a reset."""
  rows, attempts = [], 0
  max_steps = round(max_seconds / task_module.CONTROL_TIMESTEP)
  with tqdm.tqdm(total=count, unit='state', desc='Recording hand-overs', mininterval=2.0) as bar:
    while len(rows) < count:
      attempts += 1
      timestep = env.reset()
      steps, waited = rng.randint(max_steps + 1), 0
      while not timestep.last() and (steps > 0 or (
          env.task.grasp_state.num_contacts < sequencer.FIRM_CONTACTS
          and waited < sequencer.MAX_WAIT_STEPS)):
        waited += steps <= 0
        steps -= 1
        timestep = env.step(actor.select_action(timestep.observation))
      state = env.task.grasp_state
      if not timestep.last() and not state.dropped:
        rows.append(settled_grasps.snapshot(env.physics, state))
        bar.update()
  return settled_grasps.stack(rows, attempts)


def main(argv):
  del argv  # Unused.
  run = _RUN.value or f'runs/gait_{_OBJECT.value}_z'
  out = pathlib.Path(_OUT.value or f'runs/handovers/{_OBJECT.value}_from_'
                     f'{pathlib.Path(run).name}.npz')
  try:
    settings, config, saved = loading.load_run(run)
  except checkpoints.CheckpointError as e:
    cli.fail(e)
  if settings['task'].split('_')[1] != _OBJECT.value:
    cli.fail(f'{run} trained on {settings["task"]}, not on the {_OBJECT.value}')
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  from agents.ppo import collection  # pylint: disable=g-import-not-at-top
  env = suite.load('hand', settings['task'],
                   task_kwargs=loading.task_kwargs(settings, random=_SEED.value))
  actor = loading.greedy_actor(config, saved, collection.observation_keys(env),
                               env.action_spec().shape[0])
  bank = record(env, actor, _GRASPS.value, _MAX_SECONDS.value,
                np.random.RandomState(_SEED.value))
  grasp_bank.write(out, recorded_grasps.bank_key(env.physics.model.ptr), bank)
  env.close()
  print(f'{len(bank["qpos"])} states of {bank["attempts"]} tries (the others dropped) '
        f'from {run}: {out}; contacts 0..5: {np.bincount(bank["contacts"], minlength=6).tolist()}')


if __name__ == '__main__':
  app.run(main)
