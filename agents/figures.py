"""The paper's figures, regenerated from the committed runs.

    python agents/figures.py fig6|fig7|fig8|fig9|orientation|randomization|reorientation|seeds

fig6: learning curves of the axis policies, as the paper's Fig. 6: episode
return (top) and radians turned per episode (bottom) against environment
steps, one column per axis (z: finger-gaiting, x: finger-pivoting), one colour
per object, Stable Grasp Sampling solid and the fixed initial grasp dashed.
It reads `runs/<task>/metrics.csv` and `runs/fixed/<task>/metrics.csv` for
every task of those axes that has them, and writes `runs/figures/fig6.png` and
`fig6.json`: per run, the steps at which the smoothed training rotation first
passed the click (`run_logs.click_threshold` of its training episodes: a turn
per 30 s, at least half a turn) beside the paper's, the final return and
radians (the mean of the last 5 % of iterations), the loop's wall-clock, the
run's `evaluation.json` where it has one, and how many seeds of its settings
were tried and found the skill (`seeds_of`). It prints them as the results
results table. A run started from another's policy (`run_ppo.py
--init_from`) counts the other's steps too, and theirs in turn: its curve
starts where they end.

fig7: robustness, as the paper's Fig. 7: the z-axis policies of the cube and
the sphere (`runs/gait_{cube,sphere}_z`, and `runs/no_qd/...` trained without q_d)
evaluated under white noise on q, c and t_n and a random force on the object,
`--levels` levels from none to the paper's largest, `--episodes` a level.

fig8: transfer, as the paper's Fig. 8: every z-axis policy
(`runs/gait_<object>_z`, and `runs/no_qd/gait_<object>_z`) on every object; the transfer score
R_ij / R_ii (mean return of the policy of object i on object j over its own),
and the median radians.

fig9: the observation ablations, as the paper's Fig. 9: the learning curves of
`runs/ablations/<n>/` for the paper's twelve observation sets on the cube
(`studies.ABLATIONS`), with the steps to the click and the final radians.

orientation: every axis policy (`runs/gait_<object>_<axis>`, trained palm up,
and `runs/any_orientation/gait_<object>_<axis>`, trained over random
orientations) with the hand turned about its x axis by each of `--tilts`
degrees, from SGS grasps settled under that gravity: median radians per 30 s
and drop rate against the tilt, `--episodes` a tilt.

randomization: every z gait (`runs/gait_<object>_z`, trained nominal, and
`runs/randomized/gait_<object>_z`, trained under `randomization` "train")
under no randomisation, "train" and "held_out": median radians per 30 s and
drop rate, `--episodes` a cell.

seeds: each task's seeds (`runs/seeds/<task>/`, and `runs/<task>/` where it
is one of them) with the interquartile means and stratified-bootstrap
intervals of rliable (Agarwal et al. 2021), a performance profile, and Fig. 6
as each task's band of seeds beside the paper's click (`seeds`).

Each writes `runs/figures/figN.png` and `figN.json` and prints a table;
reorientation prints the re-orientation table (`reorientation`).
"""

import io
import json
import math
import os
import pathlib

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import numpy as np

from agents import seed_statistics
from agents.ppo import config as config_module
from agents.ppo import run_logs
from agents.ppo import studies
from dmgait import atomic
from dmgait import objects

_RUNS = flags.DEFINE_string('runs', 'runs', 'Where the runs live, one directory per task.')
_OUT = flags.DEFINE_string('out', 'runs/figures', 'Where the figure and its numbers go.')
_EPISODES = flags.DEFINE_integer('episodes', 20,
                                 'fig7, fig8, orientation, randomization: episodes per evaluation.')
_LEVELS = flags.DEFINE_integer('levels', 5, 'fig7: levels of each disturbance, from none to its largest.')
_SEED = flags.DEFINE_integer('seed', 1000,
                             'fig7, fig8, orientation, randomization: seed of the evaluation episodes.')
_TILTS = flags.DEFINE_list('tilts', ['0', '30', '60', '90', '135', '180'],
                           'orientation: the hand\'s turns about its x axis, in degrees.')
_PROCESSES = flags.DEFINE_integer('processes', os.cpu_count(),
                                  'fig7, fig8, orientation, randomization: evaluations at once.')
_AXES = (('z', 'finger-gaiting about z'), ('x', 'finger-pivoting about x'))
# The paper's steps to the click (millions, read off its Fig. 6), by axis and object.
PAPER_CLICK_M = dict(
    z=dict(sphere=(3, 4), cylinder=(4, 5), icosahedron=(6, 6), dodecahedron=(6, 7), cube=(6, 7)),
    x=dict(sphere=(10, 10), cylinder=(14, 15), icosahedron=(14, 15), dodecahedron=(14, 15),
           cube=(14, 15)))
# What the results table takes from a run's evaluation.json (agents/evaluate.py --json).
_EVALUATION_KEYS = ('episodes', 'rotation_rad_median', 'rotation_rad_mean',
                    'rotation_fingertips_rad_median', 'drop_rate', 'regrasps_median')
_INITS = (('', 'SGS', '-'), ('fixed/', 'fixed', '--'))
# What a seed must do to have found its axis's skill: the median radians per
# 30 s of its evaluation.json (a turn about z, half a turn about x), with at
# most this share of episodes dropped.
FOUND_RAD = dict(z=2 * math.pi, x=math.pi)
FOUND_DROPS = 0.2


def curve(rows, key, offset=0):
  """(steps in millions, smoothed values) of a metrics column, empty rows left out.

  `offset`: steps trained before the run's own, by the run it started from.
  """
  kept = [r for r in rows if r.get(key) not in (None, '', 'nan')]
  return ([(int(r['env_steps']) + offset) / 1e6 for r in kept],
          run_logs.smooth([float(r[key]) for r in kept]))


def episode_seconds(settings):
  """The length of a run's training episodes, from its config.json."""
  return run_logs.episode_seconds(config_module.from_json(settings['ppo']))


def summary(rows, seconds, offset=0):
  """Steps to the click, and the final return and radians, of a run's rows."""
  steps, rotation = curve(rows, 'rotation_rad', offset)
  _, returns = curve(rows, 'episode_return', offset)
  threshold = run_logs.click_threshold(seconds)
  click = next((s for s, r in zip(steps, rotation) if r >= threshold), None)
  tail = max(1, len(rotation) // 20)
  return dict(env_steps=int(round(steps[-1] * 1e6)) if steps else 0,
              training_episode_seconds=seconds, click_rad=threshold,
              steps_to_click=None if click is None else int(round(click * 1e6)),
              final_return=sum(returns[-tail:]) / tail if returns else None,
              final_rotation_rad=sum(rotation[-tail:]) / tail if rotation else None)


def _pyplot():
  import matplotlib  # pylint: disable=g-import-not-at-top
  matplotlib.use('Agg')
  from matplotlib import pyplot  # pylint: disable=g-import-not-at-top
  return pyplot


def _save(figure, numbers, out, name):
  """Writes the figure and its numbers, atomically, as `out`/`name`.png and .json."""
  from matplotlib import pyplot  # pylint: disable=g-import-not-at-top
  figure.tight_layout()
  buffer = io.BytesIO()
  figure.savefig(buffer, format='png', dpi=100)
  pyplot.close(figure)
  out = pathlib.Path(out)
  atomic.write_bytes(out / f'{name}.png', buffer.getvalue())
  atomic.write_bytes(out / f'{name}.json', json.dumps(numbers, indent=2).encode())


def fig6(runs, out):
  """Draws Fig. 6 from whatever axis-policy runs `runs` holds; returns its numbers."""
  pyplot = _pyplot()
  figure, panels = pyplot.subplots(2, len(_AXES), figsize=(12, 7), sharex=True, squeeze=False)
  colours = dict(zip(objects.SHAPES, pyplot.rcParams['axes.prop_cycle'].by_key()['color']))
  numbers = {}
  for column, (axis, title) in enumerate(_AXES):
    top, bottom = panels[0][column], panels[1][column]
    clicks = set()  # The click thresholds of this axis's runs.
    for shape in objects.SHAPES:
      for prefix, label, style in _INITS:
        name = f'{prefix}gait_{shape}_{axis}'
        path = pathlib.Path(runs) / name / 'metrics.csv'
        if not path.is_file():
          continue
        try:
          rows = run_logs.read(path)
          settings = json.loads((path.parent / 'config.json').read_text())
          source = settings.get('init_from')
          started_from = source and _below(runs, source['run'])
          offset = steps_before(settings, runs)
          numbers[name] = summary(rows, episode_seconds(settings), offset)
          numbers[name].update(
              wall_clock_s=float(rows[-1]['wall_time_s']),
              paper_click_steps_m=None if prefix else PAPER_CLICK_M[axis][shape],
              init_from=started_from,
              evaluation=_evaluation(path.parent),
              seeds=seeds_of(runs, path.parent, settings, axis))
          clicks.add(numbers[name]['click_rad'])
          start = f', from {started_from}\'s' if source else ''
          for panel, key in ((top, 'episode_return'), (bottom, 'rotation_rad')):
            panel.plot(*curve(rows, key, offset), style, color=colours[shape],
                       label=f'{shape} ({label}{start})')
        except (OSError, KeyError, TypeError, ValueError) as e:
          cli.fail(f'{path.parent} is not a run of run_ppo.py ({e})')
    top.set_title(title)
    top.set_ylabel('episode return')
    bottom.set_ylabel('radians turned per training episode')
    bottom.set_xlabel('environment steps (millions)')
    for threshold in clicks:
      bottom.axhline(threshold, color='grey', lw=0.8, ls=':')
    if not top.lines:
      top.text(0.5, 0.5, 'no runs yet', ha='center', transform=top.transAxes)
    for panel in (top, bottom):
      panel.grid(alpha=0.3)
      if any(not line.get_label().startswith('_') for line in panel.lines):
        panel.legend(fontsize=8, loc='upper left')
  if not numbers:
    cli.fail(f'no axis-policy runs in {runs}: expected runs/[fixed/]gait_<object>_<z|x>/metrics.csv')
  _save(figure, numbers, out, 'fig6')
  return numbers


def _below(runs, run):
  """`run` (a path from the directory that holds `runs`) as a path within `runs`."""
  path = pathlib.PurePath(run)
  if path.parts[:1] == (pathlib.PurePath(runs).name,):
    return str(path.relative_to(path.parts[0]))
  return path.name


def steps_before(settings, runs):
  """Steps trained before a run's own: those of the run it started from, and of its start.

  A run of `run_ppo.py --init_from` records its source's path (from the
  directory that holds `runs`) and steps; a chain of them (sphere, then
  dodecahedron, then cube) counts every run before.
  """
  source = settings.get('init_from')
  if not source:
    return 0
  config = pathlib.Path(runs).parent / source['run'] / 'config.json'
  try:
    before = json.loads(config.read_text())
  except (OSError, ValueError) as e:
    cli.fail(f'{config.parent}, which a run started from, is not a run of run_ppo.py ({e}): '
             'its steps count too')
  return source['env_steps'] + steps_before(before, runs)


def _recipe(settings):
  """A run's settings but for its seed: what its seeds share."""
  return json.dumps({k: v for k, v in settings.items() if k != 'seed'}, sort_keys=True)


def seeds_of(runs, run, settings, axis):
  """The seeds trained with `run`'s `settings` but for the seed: its own, and `runs/seeds/`'s.

  A task's seeds live in `runs/seeds/<task>/seed_<n>/`. Returns {'tried':
  seeds, 'found': the seeds whose evaluation.json meets `FOUND_RAD` and
  `FOUND_DROPS`}.
  """
  key = _recipe
  tried, found = set(), set()
  for path in [pathlib.Path(run) / 'config.json',
               *(pathlib.Path(runs) / 'seeds' / settings['task']).glob('*/config.json')]:
    try:
      other = json.loads(path.read_text())
    except (OSError, ValueError):
      continue  # Not a run; fig6 reads its own runs strictly.
    if not isinstance(other, dict) or 'seed' not in other or key(other) != key(settings):
      continue
    tried.add(other['seed'])
    evaluation = _evaluation(path.parent)
    if (evaluation and evaluation['rotation_rad_median'] >= FOUND_RAD[axis]
        and evaluation['drop_rate'] <= FOUND_DROPS):
      found.add(other['seed'])
  return dict(tried=sorted(tried), found=sorted(found))


def _evaluation(run):
  """The results-table numbers of `run`'s evaluation.json, or None before it is evaluated."""
  path = run / 'evaluation.json'
  if not path.is_file():
    return None
  evaluation = json.loads(path.read_text())
  return {key: evaluation[key] for key in _EVALUATION_KEYS}


def _millions(steps):
  """Steps as millions, or – where there are none (no click)."""
  return '–' if steps is None else f'{steps / 1e6:.2f} M'


def results_table(numbers):
  """fig6's numbers as a markdown table, a line a run."""
  lines = ['| run | steps | click at (paper) | median / mean rad per 30 s | by fingertips | '
           'drops | regrasps | seeds that found it | loop wall-clock |',
           '|---|---|---|---|---|---|---|---|---|']
  for run, n in numbers.items():
    click = _millions(n['steps_to_click'])
    if n['paper_click_steps_m']:
      low, high = n['paper_click_steps_m']
      click += f' ({low} M)' if low == high else f' ({low}–{high} M)'
    e = n['evaluation']
    evaluated = (['not evaluated'] + [''] * 3 if e is None else [
        f'{e["rotation_rad_median"]:.2f} / {e["rotation_rad_mean"]:.2f}',
        f'{e["rotation_fingertips_rad_median"]:.2f}', f'{100 * e["drop_rate"]:.0f} %',
        f'{e["regrasps_median"]:g}'])
    if n['init_from']:
      click += f', from {n["init_from"]}\'s'
    seeds = f'{len(n["seeds"]["found"])} of {len(n["seeds"]["tried"])}'
    lines.append(f'| `{run}` | {n["env_steps"] / 1e6:.2f} M | {click} | ' + ' | '.join(evaluated)
                 + f' | {seeds} | {n["wall_clock_s"] / 60:.1f} min |')
  return '\n'.join(lines)


_FEEDBACK = (('', 'all feedback'), ('no_qd/', 'without q_d'))


def _runs_of(runs, names):
  """The names of `names` that are trained runs (a config.json and checkpoints) in `runs`."""
  return [n for n in names if (pathlib.Path(runs) / n / 'config.json').is_file()]


def fig7(runs, out, levels, episodes, seed, processes):
  """Evaluates and draws Fig. 7 for the cube's and the sphere's z-axis runs; returns its numbers."""
  names = _runs_of(runs, [f'{prefix}gait_{shape}_z' for shape in ('cube', 'sphere')
                          for prefix, _ in _FEEDBACK])
  if not names:
    cli.fail(f'no z-axis runs of the cube or the sphere in {runs}: expected '
             'gait_cube_z, gait_sphere_z (and no_qd/gait_<object>_z)')
  if levels < 2:
    cli.fail(f'--levels must be at least 2 (none and the largest), got {levels}')
  by_path = studies.robustness([str(pathlib.Path(runs) / n) for n in names], levels,
                               episodes, seed, processes)
  numbers = dict(episodes=episodes, seed=seed, runs=dict(zip(names, by_path.values())))
  pyplot = _pyplot()
  rows = (('return_mean', 'average return'), ('rotation_rad_median', 'median radians / 30 s'),
          ('drop_rate', 'drop rate'))
  figure, panels = pyplot.subplots(len(rows), len(names), figsize=(3.6 * len(names) + 1, 8),
                                   sharex=True, squeeze=False)
  for column, name in enumerate(names):
    for row, (key, label) in enumerate(rows):
      panel = panels[row][column]
      for disturbance, what, largest, unit in studies.DISTURBANCES:
        sweep = numbers['runs'][name][disturbance]
        panel.plot([level / largest for level in sweep['levels']], sweep[key], 'o-', ms=3,
                   label=f'{what} (to {largest:g} {unit})')
      panel.grid(alpha=0.3)
      if column == 0:
        panel.set_ylabel(label)
    panels[0][column].set_title(name)
    panels[-1][column].set_xlabel('disturbance / its largest level')
  panels[0][0].legend(fontsize=7, loc='lower left')
  _save(figure, numbers, out, 'fig7')
  print(f'{"run":22s} {"disturbance":22s} median radians (drop rate) at each level')
  for name in names:
    for disturbance, what, largest, unit in studies.DISTURBANCES:
      sweep = numbers['runs'][name][disturbance]
      cells = '  '.join(f'{r:5.2f} ({d:.0%})' for r, d in
                        zip(sweep['rotation_rad_median'], sweep['drop_rate']))
      print(f'{name:22s} {what:22s} {cells}   (0 to {largest:g} {unit})')
  return numbers


def fig8(runs, out, episodes, seed, processes):
  """Evaluates and draws Fig. 8: every z-axis policy on every object; returns its numbers."""
  tasks = [f'gait_{shape}_z' for shape in objects.SHAPES]
  numbers = dict(episodes=episodes, seed=seed, objects=list(objects.SHAPES), sets={})
  for prefix, label in _FEEDBACK:
    names = _runs_of(runs, [f'{prefix}{task}' for task in tasks])
    results = studies.transfer([str(pathlib.Path(runs) / n) for n in names], tasks,
                               episodes, seed, processes)
    by_object = dict(zip([n[len(f'{prefix}gait_'):-len('_z')] for n in names], results.values()))
    returns, radians, scores = [], [], []
    for shape, task in zip(objects.SHAPES, tasks):
      row = by_object.get(shape)
      own = row[task]['return_mean'] if row else None
      returns.append([row[t]['return_mean'] for t in tasks] if row else None)
      radians.append([row[t]['rotation_rad_median'] for t in tasks] if row else None)
      scores.append([row[t]['return_mean'] / own for t in tasks] if row and own > 0 else None)
    numbers['sets'][label] = dict(runs=names, returns=returns, radians=radians,
                                  transfer_scores=scores)
  if not any(s['runs'] for s in numbers['sets'].values()):
    cli.fail(f'no z-axis runs in {runs}: expected gait_<object>_z (and no_qd/gait_<object>_z)')
  pyplot = _pyplot()
  figure, panels = pyplot.subplots(2, len(_FEEDBACK), figsize=(11, 9.5), squeeze=False)
  for column, (_, label) in enumerate(_FEEDBACK):
    matrices = numbers['sets'][label]
    for row, (key, title, vmax, cmap) in enumerate((
        ('transfer_scores', 'transfer score R_ij / R_ii', 2.0, 'Greens'),
        ('radians', 'median radians per 30 s', None, 'Blues'))):
      values = [[math.nan] * len(tasks) if r is None else r for r in matrices[key]]
      panel = panels[row][column]
      panel.imshow(values, cmap=cmap, vmin=0.0, vmax=vmax)
      for i, r in enumerate(values):
        for j, v in enumerate(r):
          panel.text(j, i, 'not trained' if math.isnan(v) and j == 2 else
                     ('' if math.isnan(v) else f'{v:.2f}'), ha='center', va='center', fontsize=8)
      panel.set_xticks(range(len(tasks)), objects.SHAPES, rotation=30)
      panel.set_yticks(range(len(tasks)), objects.SHAPES)
      panel.set_title(f'{title}, {label}', fontsize=10)
      panel.set_xlabel('transferred to')
      panel.set_ylabel('trained on')
  _save(figure, numbers, out, 'fig8')
  for label, matrices in numbers['sets'].items():
    print(f'{label}: transfer score (median radians); rows trained on, columns evaluated on')
    print(f'{"":14s}' + ''.join(f'{shape:>16s}' for shape in objects.SHAPES))
    for shape, scores, radians in zip(objects.SHAPES, matrices['transfer_scores'],
                                      matrices['radians']):
      cells = ('not trained' if radians is None else ''.join(
          f'{"-" if scores is None else format(score, ".2f"):>8s} ({r:5.2f})'
          for score, r in zip(scores or [None] * len(radians), radians)))
      print(f'{shape:14s}{cells}')
  return numbers


_MOUNTINGS = (('', 'trained palm up', '--'), ('any_orientation/', 'trained at random orientations', '-'))


def orientation(runs, out, tilts_deg, episodes, seed, processes):
  """Evaluates and draws the axis policies with the hand turned about x; returns the numbers."""
  names = _runs_of(runs, [f'{prefix}gait_{shape}_{axis}' for axis, _ in _AXES
                          for shape in objects.SHAPES for prefix, _, _ in _MOUNTINGS])
  if not names:
    cli.fail(f'no axis runs in {runs}: expected gait_<object>_<z|x> '
             '(and any_orientation/gait_<object>_<z|x>)')
  try:
    tilts = [float(t) for t in tilts_deg]
  except ValueError:
    tilts = []
  if not tilts or not all(0.0 <= t <= 180.0 for t in tilts):
    cli.fail(f'--tilts must be degrees in [0, 180], comma-separated; got {",".join(tilts_deg)}')
  by_path = studies.orientation([str(pathlib.Path(runs) / n) for n in names], tilts,
                                episodes, seed, processes)
  numbers = dict(episodes=episodes, seed=seed, tilts_deg=tilts,
                 runs=dict(zip(names, by_path.values())))
  pyplot = _pyplot()
  rows = (('rotation_rad_median', 'median radians / 30 s'), ('drop_rate', 'drop rate'))
  figure, panels = pyplot.subplots(len(rows), len(_AXES), figsize=(11, 7), sharex=True,
                                   squeeze=False)
  colours = dict(zip(objects.SHAPES, pyplot.rcParams['axes.prop_cycle'].by_key()['color']))
  for column, (axis, title) in enumerate(_AXES):
    for name in names:
      prefix, label, style = next(m for m in _MOUNTINGS[::-1] if name.startswith(m[0]))
      shape = name[len(prefix) + len('gait_'):-len('_z')]
      if not name.endswith(f'_{axis}'):
        continue
      for row, (key, _) in enumerate(rows):
        panels[row][column].plot(tilts, numbers['runs'][name][key], style, marker='o', ms=3,
                                 color=colours[shape], label=f'{shape}, {label}')
    panels[0][column].set_title(title)
    panels[-1][column].set_xlabel('hand turned about x (°): 0 palm up, 90 sideways, 180 down')
    for row, (_, label) in enumerate(rows):
      panels[row][column].grid(alpha=0.3)
      panels[row][0].set_ylabel(label)
  for panel in panels[0]:
    if panel.lines:
      panel.legend(fontsize=7)
  _save(figure, numbers, out, 'orientation')
  print(f'{"run":36s} ' + ''.join(f'{t:>14g}°' for t in tilts))
  for name in names:
    sweep = numbers['runs'][name]
    print(f'{name:36s} ' + ''.join(f'{r:7.2f} ({d:4.0%})' for r, d in
                                   zip(sweep['rotation_rad_median'], sweep['drop_rate'])))
  return numbers


_PHYSICS = (('', 'trained nominal'), ('randomized/', 'trained randomised'))


def randomization(runs, out, episodes, seed, processes):
  """Evaluates and draws the z gaits under each randomisation; returns the numbers."""
  names = _runs_of(runs, [f'{prefix}gait_{shape}_z' for shape in objects.SHAPES
                          for prefix, _ in _PHYSICS])
  if not names:
    cli.fail(f'no z-axis runs in {runs}: expected gait_<object>_z (and randomized/gait_<object>_z)')
  by_path = studies.randomization([str(pathlib.Path(runs) / n) for n in names], episodes,
                                  seed, processes)
  numbers = dict(episodes=episodes, seed=seed, randomizations=list(studies.RANDOMIZATIONS),
                 runs=dict(zip(names, by_path.values())))
  pyplot = _pyplot()
  figure, panels = pyplot.subplots(1, 2, figsize=(11, 4.5), squeeze=False)
  width = 0.8 / len(names)
  for i, name in enumerate(names):
    for panel, key in zip(panels[0], ('rotation_rad_median', 'drop_rate')):
      positions = np.arange(len(studies.RANDOMIZATIONS)) + (i - len(names) / 2 + 0.5) * width
      panel.bar(positions, numbers['runs'][name][key], width, label=name)
  for panel, label in zip(panels[0], ('median radians / 30 s', 'drop rate')):
    panel.set_xticks(range(len(studies.RANDOMIZATIONS)), studies.RANDOMIZATIONS)
    panel.set_ylabel(label)
    panel.grid(alpha=0.3, axis='y')
  panels[0][0].legend(fontsize=7)
  _save(figure, numbers, out, 'randomization')
  print(f'{"run":28s} ' + ''.join(f'{r:>16s}' for r in studies.RANDOMIZATIONS))
  for name in names:
    sweep = numbers['runs'][name]
    print(f'{name:28s} ' + ''.join(f'{r:9.2f} ({d:4.0%})' for r, d in
                                   zip(sweep['rotation_rad_median'], sweep['drop_rate'])))
  return numbers


def _ablation(runs, number):
  """Ablation `number`'s trained stages: (task, rows, settings, offset) each, first to last.

  The stages are read back from the last one trained, each from the run its
  config.json says it started from (`init_from`).
  """
  stage_dirs = [studies.ablation_run(number)] + [
      r for r, _, _ in studies.ablation_runs(number)[-2::-1]]
  run = next((pathlib.Path(runs) / d for d in stage_dirs
              if (pathlib.Path(runs) / d / 'metrics.csv').is_file()), None)
  stages = []
  while run is not None:
    try:
      settings = json.loads((run / 'config.json').read_text())
      rows = run_logs.read(run / 'metrics.csv')
      trained, source = settings['task_kwargs']['observations'], settings.get('init_from')
    except (OSError, KeyError, ValueError) as e:
      cli.fail(f'{run} is not a run of run_ppo.py ({e})')
    if set(trained) != set(studies.ABLATIONS[number]):
      cli.fail(f'{run} trained with observations {",".join(trained)}, but ablation #{number} '
               f'is {",".join(studies.ABLATIONS[number])}')
    stages.insert(0, (settings['task'], rows, settings, steps_before(settings, runs)))
    run = source and pathlib.Path(runs).parent / source['run']
  tasks = [task for task, _ in studies.ABLATION_STAGES]
  if [task for task, _, _, _ in stages] != tasks[:len(stages)]:
    cli.fail(f'ablation #{number}\'s stages trained on {[t for t, _, _, _ in stages]}, but its '
             f'stages are {tasks}')
  return stages


def fig9(runs, out):
  """Draws Fig. 9 from the ablations' stages (`studies.ablation_runs`); returns its numbers.

  Each panel is one observation set's learning curve over its stages, the
  sphere's then the cube's; the table gives each stage's click and the last
  stage's final return and radians.
  """
  numbers, curves = {}, {}
  for number, observations in studies.ABLATIONS.items():
    stages = _ablation(runs, number)
    if not stages:
      continue
    curves[number] = [(task, curve(rows, 'episode_return', offset))
                      for task, rows, _, offset in stages]
    numbers[number] = dict(observations=list(observations), stages={
        task: summary(rows, episode_seconds(settings), offset)
        for task, rows, settings, offset in stages})
  if not numbers:
    cli.fail(f'no ablation runs in {runs}; train #2 with: '
             + ' && '.join(studies.ablation_commands(2)))
  pyplot = _pyplot()
  components = ('q', 'q_d', 'c', 't_n', 'n_hat')
  figure, panels = pyplot.subplots(3, 4, figsize=(12, 10), sharex=True, sharey=True)
  for panel, (number, observations) in zip(panels.flat, studies.ABLATIONS.items()):
    strip = panel.inset_axes([0.0, 1.02, 1.0, 0.12])  # Above the curves.
    strip.set_xlim(0, len(components))
    strip.set_ylim(0, 1)
    strip.set_xticks([i + 0.5 for i in range(len(components))], components, fontsize=7)
    strip.xaxis.tick_top()
    strip.set_yticks([])
    for i, component in enumerate(components):
      strip.axvline(i, color='grey', lw=0.8)
      if component in observations:
        strip.plot(i + 0.5, 0.5, 'o', color='0.2', ms=6)
    panel.set_title(f'#{number}', pad=30)
    panel.grid(alpha=0.3)
    if number in curves:
      for (task, (steps, returns)), colour in zip(curves[number], ('0.6', 'C0')):
        panel.plot(steps, returns, color=colour, label=task)
    else:
      panel.text(0.5, 0.4, 'not trained', ha='center', transform=panel.transAxes)
  for panel in panels[:, 0]:
    panel.set_ylabel('average return')
  for panel in panels[-1]:
    panel.set_xlabel('million steps')
  panels.flat[0].legend(fontsize=7, loc='center right')
  _save(figure, numbers, out, 'fig9')
  tasks = [task for task, _ in studies.ABLATION_STAGES]
  print(f'{"#":>3s} {"observations":24s} ' + ''.join(f'{"click, " + t:>22s}' for t in tasks)
        + f' {"steps":>7s} {"return":>7s} {"rad":>6s}   (steps count every stage)')
  for number, observations in studies.ABLATIONS.items():
    stages = numbers[number]['stages'] if number in numbers else {}
    clicks = ''.join(f'{_millions(stages[t]["steps_to_click"]) if t in stages else "-":>22s}'
                     for t in tasks)
    line = f'{number:3d} {",".join(observations):24s} {clicks}'
    if tasks[-1] in stages:
      last = stages[tasks[-1]]
      line += (f' {last["env_steps"] / 1e6:5.2f} M {last["final_return"]:7.1f} '
               f'{last["final_rotation_rad"]:6.2f}')
    else:
      line += '   train: ' + ' && '.join(studies.ablation_commands(number)[len(stages):])
    print(line)
  return numbers


def reorientation(runs, out):
  """The re-orientation table: each object's pair, its evaluation, and its sets of targets.

  Reads `runs/reorient/<object>/`: pair.json, evaluation.json (50 targets of
  seed 2000, both sensings) and targets/seed_<s>.json (100 targets each, the
  object's pose); writes `reorientation.json`.
  """
  numbers = {}
  for shape in objects.SHAPES:
    home = pathlib.Path(runs) / 'reorient' / shape
    if not (home / 'evaluation.json').is_file():
      continue
    try:
      evaluation = json.loads((home / 'evaluation.json').read_text())
      sets = [json.loads(p.read_text())['sensing']['object']
              for p in sorted((home / 'targets').glob('seed_*.json'))]
    except (OSError, ValueError, KeyError) as e:
      cli.fail(f'{home} does not hold re-orientation results of agents/reorient.py ({e})')
    targets = sum(r['episodes'] for r in sets)
    numbers[shape] = dict(
        runs=evaluation['runs'], **{sensing: {k: r[k] for k in (
            'episodes', 'success_rate', 'drop_rate', 'seconds_to_success_median',
            'predicted_seconds_median')} for sensing, r in evaluation['sensing'].items()},
        targets=dict(episodes=targets, success_rate=targets and sum(
            r['success_rate'] * r['episodes'] for r in sets) / targets, drop_rate=targets and sum(
                r['drop_rate'] * r['episodes'] for r in sets) / targets))
  if not numbers:
    cli.fail(f'no re-orientation results in {runs}/reorient: make them with '
             'python agents/reorient.py --object <object> --json')
  atomic.write_bytes(pathlib.Path(out) / 'reorientation.json',
                     json.dumps(numbers, indent=2).encode())
  print('| object | z, x policies | object sensing: success, drops, s to success (plan) | '
        'hand sensing: success, drops | more targets (object sensing): n, success, drops |')
  print('|---|---|---|---|---|')
  for shape, n in numbers.items():
    cells = []
    for sensing in ('object', 'hand'):
      r = n.get(sensing)
      cells.append('–' if r is None else f'{r["success_rate"]:.0%}, {r["drop_rate"]:.0%}' + (
          f', {r["seconds_to_success_median"]:.1f} s ({r["predicted_seconds_median"]:.1f} s)'
          if sensing == 'object' and r['seconds_to_success_median'] else ''))
    t = n['targets']
    more = (f'{t["episodes"]:,}, {t["success_rate"]:.1%}, {t["drop_rate"]:.1%}'
            if t['episodes'] else '–')
    print(f'| {shape} | `{n["runs"]["z"]}`, `{n["runs"].get("x", "–")}` | {cells[0]} | '
          f'{cells[1]} | {more} |')
  return numbers


def seed_runs(runs):
  """{task: {seed: run directory}}: the seeds of `runs`/seeds/<task>/, and `runs`/<task>/
  where it is a seed of their recipe."""
  found = {}
  for home in sorted((pathlib.Path(runs) / 'seeds').glob('*/')):
    members = {}
    for path in [pathlib.Path(runs) / home.name, *sorted(home.glob('seed_*'))]:
      try:
        members[path] = json.loads((path / 'config.json').read_text())
      except (OSError, ValueError):
        continue  # Not a run (runs/<task> may be none).
    recipes = {_recipe(s) for p, s in members.items() if p.parent == home}
    if len(recipes) > 1:
      cli.fail(f'the seeds in {home} were trained with different settings: each task\'s seeds '
               'share every setting but the seed')
    found[home.name] = {s['seed']: p for p, s in members.items() if _recipe(s) in recipes}
  return found


def _seed_numbers(runs, run):
  """A seed's training curve, steps to the click and evaluation (None before it is evaluated)."""
  settings = json.loads((run / 'config.json').read_text())
  rows = run_logs.read(run / 'metrics.csv')
  offset = steps_before(settings, runs)
  return (curve(rows, 'rotation_rad', offset),
          summary(rows, episode_seconds(settings), offset), _evaluation(run))


def seeds(runs, out):
  """Each task's seeds with rliable's statistics, and Fig. 6 as bands of seeds; returns the numbers.

  Per task: each seed's median radians per 30 s (evaluation.json) and steps to
  the click (a seed that never clicked counts at the steps it trained: a lower
  bound), their IQM with a stratified-bootstrap 95 % interval. Over tasks: the
  IQM of the score (radians per 30 s over `FOUND_RAD`: 1 is a turn about z,
  half a turn about x, per 30 s) and its performance profile.
  """
  pyplot = _pyplot()
  figure, panels = pyplot.subplots(1, len(_AXES) + 1, figsize=(16, 4.5), squeeze=False)
  colours = dict(zip(objects.SHAPES, pyplot.rcParams['axes.prop_cycle'].by_key()['color']))
  numbers, scores = {}, {}
  for task, members in seed_runs(runs).items():
    shape, axis = task.split('_')[1], task.split('_')[2]
    try:
      seen = {seed: _seed_numbers(runs, run) for seed, run in sorted(members.items())}
    except (OSError, KeyError, TypeError, ValueError) as e:
      cli.fail(f'a seed of {task} is not a run of run_ppo.py ({e})')
    evaluated = {seed: e for seed, (_, _, e) in seen.items() if e}
    clicks = [(n['steps_to_click'] or n['env_steps']) / 1e6 for _, n, _ in seen.values()]
    finals = [e['rotation_rad_median'] for e in evaluated.values()]
    numbers[task] = dict(
        seeds=sorted(seen), paper_click_steps_m=PAPER_CLICK_M[axis][shape],
        steps_to_click_m={seed: n['steps_to_click'] and n['steps_to_click'] / 1e6
                          for seed, (_, n, _) in seen.items()},
        clicked=sum(n['steps_to_click'] is not None for _, n, _ in seen.values()),
        click_iqm_m=[float(x) for x in seed_statistics.stratified_bootstrap(
            {task: clicks}, seed_statistics.iqm)],
        rotation_rad={seed: e['rotation_rad_median'] for seed, e in evaluated.items()},
        drop_rate={seed: e['drop_rate'] for seed, e in evaluated.items()},
        rotation_iqm_rad=[float(x) for x in seed_statistics.stratified_bootstrap(
            {task: finals}, seed_statistics.iqm)] if finals else None)
    if finals:
      scores[task] = [f / FOUND_RAD[axis] for f in finals]
    panel = panels[0][[a for a, _ in _AXES].index(axis)]
    end = min(steps[-1] for (steps, _), _, _ in seen.values())
    grid = [end * i / 200 for i in range(201)]
    curves = np.array([np.interp(grid, steps, values) for (steps, values), _, _ in seen.values()])
    colour = colours[shape]
    panel.fill_between(grid, curves.min(axis=0), curves.max(axis=0), color=colour, alpha=0.2)
    panel.plot(grid, np.median(curves, axis=0), color=colour,
               label=f'{shape}: {len(seen)} seeds, median and range')
    panel.axvspan(*numbers[task]['paper_click_steps_m'], color=colour, alpha=0.15, hatch='//')
    panel.axhline(next(iter(seen.values()))[1]['click_rad'], color='grey', lw=0.8, ls=':')
  if not numbers:
    cli.fail(f'no seeds in {runs}/seeds: train them into runs/seeds/<task>/seed_<n> '
             '(agents/run_ppo.py --seed n --run_dir ...)')
  for panel, (axis, title) in zip(panels[0], _AXES):
    panel.set_title(f'{title}: seeds (hatched: the paper\'s click)')
    panel.set_xlabel('environment steps (millions)')
    panel.set_ylabel('radians turned per training episode')
    panel.grid(alpha=0.3)
    if panel.lines:
      panel.legend(fontsize=8, loc='upper left')
    else:
      panel.text(0.5, 0.5, 'no seeds yet', ha='center', transform=panel.transAxes)
  top = math.ceil(max((max(v) for v in scores.values()), default=1.0))
  thresholds = [top * i / 100 for i in range(101)]
  aggregate = dict(tasks=sorted(scores))
  if scores:
    aggregate['score_iqm'] = [float(x) for x in seed_statistics.stratified_bootstrap(
        scores, seed_statistics.iqm)]
    profile = seed_statistics.performance_profile(scores, thresholds)
    aggregate['profile'] = dict(thresholds=thresholds, **{
        k: v.tolist() for k, v in zip(('share', 'low', 'high'), profile)})
    panel = panels[0][-1]
    panel.fill_between(thresholds, profile[1], profile[2], alpha=0.3)
    panel.plot(thresholds, profile[0], label=f'{sum(map(len, scores.values()))} runs of '
               f'{len(scores)} tasks')
    panel.set_title('performance profile (95 % stratified bootstrap)')
    panel.set_xlabel('score τ: radians per 30 s over a turn (z) or half a turn (x)')
    panel.set_ylabel('share of runs scoring above τ')
    panel.grid(alpha=0.3)
    panel.legend(fontsize=8)
  numbers = dict(tasks=numbers, over_tasks=aggregate)
  _save(figure, numbers, out, 'seeds')
  return numbers


def seeds_table(numbers):
  """seeds' numbers as a markdown table, a line a task."""
  interval = lambda v, unit: '–' if v is None else f'{v[0]:.2f} {unit} [{v[1]:.2f}, {v[2]:.2f}]'
  lines = ['| task | seeds | clicked | click IQM [95 %] (paper) | rad per 30 s IQM [95 %] | '
           'drops (median) |', '|---|---|---|---|---|---|']
  for task, n in numbers['tasks'].items():
    low, high = n['paper_click_steps_m']
    drops = sorted(n['drop_rate'].values())
    lines.append(f'| `{task}` | {len(n["seeds"])} | {n["clicked"]} | '
                 f'{interval(n["click_iqm_m"], "M")} ({low}–{high} M) | '
                 f'{interval(n["rotation_iqm_rad"], "rad")} | '
                 f'{"–" if not drops else format(drops[len(drops) // 2], ".0%")} |')
  score = numbers['over_tasks'].get('score_iqm')
  if score:
    lines.append(f'\nOver {len(numbers["over_tasks"]["tasks"])} tasks: score IQM '
                 f'{score[0]:.2f} [{score[1]:.2f}, {score[2]:.2f}]')
  return '\n'.join(lines)


def main(argv):
  commands = ('fig6', 'fig7', 'fig8', 'fig9', 'orientation', 'randomization', 'reorientation',
              'seeds')
  if len(argv) != 2 or argv[1] not in commands:
    cli.fail(f'usage: python agents/figures.py {"|".join(commands)}')
  name = argv[1]
  if name == 'fig6':
    print(results_table(fig6(_RUNS.value, _OUT.value)))
  elif name == 'fig7':
    fig7(_RUNS.value, _OUT.value, _LEVELS.value, _EPISODES.value, _SEED.value, _PROCESSES.value)
  elif name == 'fig8':
    fig8(_RUNS.value, _OUT.value, _EPISODES.value, _SEED.value, _PROCESSES.value)
  elif name == 'fig9':
    fig9(_RUNS.value, _OUT.value)
  elif name == 'randomization':
    randomization(_RUNS.value, _OUT.value, _EPISODES.value, _SEED.value, _PROCESSES.value)
  elif name == 'orientation':
    orientation(_RUNS.value, _OUT.value, _TILTS.value, _EPISODES.value, _SEED.value,
                _PROCESSES.value)
  elif name == 'seeds':
    print(seeds_table(seeds(_RUNS.value, _OUT.value)))
  else:
    reorientation(_RUNS.value, _OUT.value)
    print(f'wrote {_OUT.value}/reorientation.json')
    return
  print(f'wrote {_OUT.value}/{name}.png and {name}.json')


if __name__ == '__main__':
  app.run(main)
