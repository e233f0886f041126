"""Analyses of trained policies, the paper's (Sec. V) and the hand turned: what each evaluates.

Robustness (Fig. 7), transfer (Fig. 8) and orientation are many evaluations of trained
runs, each as `agents/evaluate.py` makes them; they run in parallel processes,
one per core, since each is independent. The ablations (Fig. 9) are training
runs, one per observation set.
"""

from concurrent import futures
import functools
import json
import math
import multiprocessing

import numpy as np

from agents.ppo import evaluation
from dmgait import hand_orientation

# Fig. 7's disturbances: (name, what it disturbs, its largest level, unit).
# The sensor noises are white, per step: joint positions (rad), contact
# positions (m, which reaches the normals derived from them), normal forces
# (relative); the force on the object is redrawn at 10 Hz.
DISTURBANCES = (
    ('q', 'joint positions q', 0.1, 'rad'),
    ('c', 'contact positions c', 0.01, 'm'),
    ('t_n', 'normal forces t_n', 0.5, 'relative'),
    ('f_obj', 'force on the object', 2.0, 'N at 10 Hz'),
)

# The paper's twelve observation sets of Fig. 9, by its numbers.
ABLATIONS = {
    1: ('q', 'q_d', 'c', 't_n', 'n_hat'),
    2: ('q', 'q_d', 'c', 't_n'),
    3: ('q', 'q_d', 'c'),
    4: ('q', 'q_d'),
    5: ('q', 'c', 't_n', 'n_hat'),
    6: ('q', 't_n', 'n_hat'),
    7: ('q', 'c', 'n_hat'),
    8: ('q', 'c', 't_n'),
    9: ('q', 't_n'),
    10: ('q', 'n_hat'),
    11: ('q',),
    12: ('c', 't_n', 'n_hat'),
}

# The ablations are of the cube about z, the paper's hardest object, trained
# the way the shipped cube policy was: in stages with the same observations,
# the sphere, then the cube started from the sphere's last policy
# (`run_ppo.py --init_from`); 8 M steps in all.
ABLATION_STAGES = (('gait_sphere_z', 5_000_000), ('gait_cube_z', 3_000_000))

# Two sets are runs of their own: #1 (all feedback) is the shipped cube run, and
# #5 (no q_d) the one that Figs. 7 and 8 compare with it.
_NAMED_ABLATIONS = {1: 'gait_cube_z', 5: 'no_qd/gait_cube_z'}


def ablation_runs(number):
  """Ablation `number`'s stages as trained anew: (run directory under runs/, task, steps) each."""
  return [(f'ablations/{number}/{task.split("_")[1]}', task, steps)
          for task, steps in ABLATION_STAGES]


def ablation_run(number):
  """Ablation `number`'s last stage under runs/; its config.json names the stage before."""
  return _NAMED_ABLATIONS.get(number) or ablation_runs(number)[-1][0]


def ablation_commands(number):
  """The commands that train ablation `number`'s stages, one after the other."""
  commands, before = [], None
  for run, task, steps in ablation_runs(number):
    start = f' --init_from runs/{before}' if before else ''
    observations = json.dumps(dict(observations=list(ABLATIONS[number])))
    commands.append(f"python agents/run_ppo.py --task {task} --task_kwargs '{observations}'"
                    f'{start} --num_steps {steps} --run_dir runs/{run}')
    before = run
  return commands


# What a study keeps of each evaluation.
KEPT = ('return_mean', 'rotation_rad_median', 'rotation_fingertips_rad_median', 'drop_rate',
        'regrasps_median')


def _evaluate(arguments, episodes, seed):
  result, _ = evaluation.evaluate_run(episodes=episodes, seed=seed, **arguments)
  return {k: result[k] for k in KEPT}


def evaluate_all(evaluations, episodes, seed, processes):
  """The kept numbers of each evaluation (a dict of `evaluate_run`'s arguments), in order.

  Every evaluation uses the same episodes' seed, so that the levels of a sweep
  differ only in what they disturb.
  """
  evaluate = functools.partial(_evaluate, episodes=episodes, seed=seed)
  if processes <= 1 or len(evaluations) <= 1:
    return [evaluate(e) for e in evaluations]
  # Spawned, not forked: JAX and MuJoCo's renderers do not survive a fork.
  context = multiprocessing.get_context('spawn')
  with futures.ProcessPoolExecutor(min(processes, len(evaluations)), mp_context=context) as pool:
    return list(pool.map(evaluate, evaluations))


def disturbance(name, level):
  """`evaluate_run`'s task options for one level of one of Fig. 7's disturbances."""
  if name == 'f_obj':
    return dict(perturbation_force=float(level))
  return dict(noise={name: float(level)})


def robustness(runs, levels, episodes, seed, processes):
  """Fig. 7's numbers: per run and disturbance, the kept numbers at each level.

  Level 0 (no disturbance) is evaluated once per run and starts every sweep.
  """
  evaluations, where = [], []
  for run in runs:
    evaluations.append(dict(run_dir=run))
    where.append((run, None, 0.0))
    for name, _, largest, _ in DISTURBANCES:
      for level in np.linspace(0.0, largest, levels)[1:]:
        evaluations.append(dict(run_dir=run, **disturbance(name, level)))
        where.append((run, name, float(level)))
  results = evaluate_all(evaluations, episodes, seed, processes)
  undisturbed = {run: r for (run, name, _), r in zip(where, results) if name is None}
  numbers = {}
  for run in runs:
    numbers[run] = {}
    for name, _, _, _ in DISTURBANCES:
      sweep = [(0.0, undisturbed[run])] + [
          (level, r) for (r_run, r_name, level), r in zip(where, results)
          if r_run == run and r_name == name]
      numbers[run][name] = dict(levels=[level for level, _ in sweep],
                                **{k: [r[k] for _, r in sweep] for k in KEPT})
  return numbers


def transfer(runs, tasks, episodes, seed, processes):
  """Fig. 8's numbers: each run (trained on one object) on every task of `tasks`.

  Returns {run: {task: kept numbers}}.
  """
  evaluations = [dict(run_dir=run, task=task) for run in runs for task in tasks]
  results = iter(evaluate_all(evaluations, episodes, seed, processes))
  return {run: {task: next(results) for task in tasks} for run in runs}


def _sweeps(runs, settings, episodes, seed, processes):
  """Each run under each of `settings` (task options): {run: kept numbers, each a list}."""
  evaluations = [dict(run_dir=run, **options) for run in runs for options in settings]
  results = iter(evaluate_all(evaluations, episodes, seed, processes))
  numbers = {}
  for run in runs:
    sweep = [next(results) for _ in settings]
    numbers[run] = {k: [r[k] for r in sweep] for k in KEPT}
  return numbers


def orientation(runs, tilts_deg, episodes, seed, processes):
  """The orientation figure's numbers: each run with the hand turned about x by each tilt.

  Returns {run: kept numbers, each a list over `tilts_deg`}.
  """
  settings = [dict(hand_orientation=hand_orientation.about_x(math.radians(t)).tolist())
              for t in tilts_deg]
  return {run: dict(tilts_deg=list(tilts_deg), **sweep)
          for run, sweep in _sweeps(runs, settings, episodes, seed, processes).items()}


RANDOMIZATIONS = ('none', 'train', 'held_out')


def randomization(runs, episodes, seed, processes):
  """The randomisation figure's numbers: each run under each of `RANDOMIZATIONS`.

  Returns {run: kept numbers, each a list over `RANDOMIZATIONS`}.
  """
  settings = [dict(randomization=None if name == 'none' else name) for name in RANDOMIZATIONS]
  return {run: dict(randomizations=list(RANDOMIZATIONS), **sweep)
          for run, sweep in _sweeps(runs, settings, episodes, seed, processes).items()}
