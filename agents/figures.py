"""The paper's figures, regenerated from the committed runs.

    python agents/figures.py fig6

fig6: learning curves of the axis policies, as the paper's Fig. 6: episode
return (top) and radians turned per episode (bottom) against environment
steps, one column per axis (z: finger-gaiting, x: finger-pivoting), one colour
per object, Stable Grasp Sampling solid and the fixed initial grasp dashed.
It reads `runs/<task>/metrics.csv` and `runs/<task>_fixed/metrics.csv` for
every task of those axes that has them, and writes `runs/figures/fig6.png` and
`fig6.json`: per run, the steps at which the smoothed training rotation first
passed a full turn per episode (the "click"), and the final return and
radians (the mean of the last 5 % of iterations).
"""

import io
import json
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))

# First: it sets the process's defaults for MuJoCo and JAX.
from agents import cli  # pylint: disable=g-import-not-at-top,g-bad-import-order
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags

from agents.ppo import run_logs
from dmgait import atomic
from dmgait import objects

_RUNS = flags.DEFINE_string('runs', 'runs', 'Where the runs live, one directory per task.')
_OUT = flags.DEFINE_string('out', 'runs/figures', 'Where the figure and its numbers go.')
_AXES = (('z', 'finger-gaiting about z'), ('x', 'finger-pivoting about x'))
_INITS = (('', 'SGS', '-'), ('_fixed', 'fixed', '--'))


def curve(rows, key):
  """(steps in millions, smoothed values) of a metrics column, empty rows left out."""
  kept = [r for r in rows if r.get(key) not in (None, '', 'nan')]
  return ([int(r['env_steps']) / 1e6 for r in kept],
          run_logs.smooth([float(r[key]) for r in kept]))


def summary(rows):
  """Steps to the click, and the final return and radians, of a run's rows."""
  steps, rotation = curve(rows, 'rotation_rad')
  _, returns = curve(rows, 'episode_return')
  click = next((s for s, r in zip(steps, rotation) if r >= 2 * math.pi), None)
  tail = max(1, len(rotation) // 20)
  return dict(env_steps=int(round(steps[-1] * 1e6)) if steps else 0,
              steps_to_click=None if click is None else int(round(click * 1e6)),
              final_return=sum(returns[-tail:]) / tail if returns else None,
              final_rotation_rad=sum(rotation[-tail:]) / tail if rotation else None)


def fig6(runs, out):
  """Draws Fig. 6 from whatever axis-policy runs `runs` holds; returns its numbers."""
  import matplotlib  # pylint: disable=g-import-not-at-top
  matplotlib.use('Agg')
  from matplotlib import pyplot  # pylint: disable=g-import-not-at-top
  figure, panels = pyplot.subplots(2, len(_AXES), figsize=(12, 7), sharex=True, squeeze=False)
  colours = dict(zip(objects.SHAPES, pyplot.rcParams['axes.prop_cycle'].by_key()['color']))
  numbers = {}
  for column, (axis, title) in enumerate(_AXES):
    top, bottom = panels[0][column], panels[1][column]
    for shape in objects.SHAPES:
      for suffix, label, style in _INITS:
        name = f'gait_{shape}_{axis}{suffix}'
        path = pathlib.Path(runs) / name / 'metrics.csv'
        if not path.is_file():
          continue
        try:
          rows = run_logs.read(path)
          numbers[name] = summary(rows)
          for panel, key in ((top, 'episode_return'), (bottom, 'rotation_rad')):
            panel.plot(*curve(rows, key), style, color=colours[shape],
                       label=f'{shape} ({label})')
        except (KeyError, ValueError) as e:
          cli.fail(f'{path} is not a metrics.csv of run_ppo.py ({e})')
    top.set_title(title)
    top.set_ylabel('episode return')
    bottom.set_ylabel('radians turned per episode')
    bottom.set_xlabel('environment steps (millions)')
    bottom.axhline(2 * math.pi, color='grey', lw=0.8, ls=':')
    if not top.lines:
      top.text(0.5, 0.5, 'no runs yet', ha='center', transform=top.transAxes)
    for panel in (top, bottom):
      panel.grid(alpha=0.3)
      if any(not line.get_label().startswith('_') for line in panel.lines):
        panel.legend(fontsize=8, loc='upper left')
  if not numbers:
    cli.fail(f'no axis-policy runs in {runs}: expected runs/gait_<object>_<z|x>[_fixed]/metrics.csv')
  figure.tight_layout()
  buffer = io.BytesIO()
  figure.savefig(buffer, format='png', dpi=100)
  pyplot.close(figure)
  out = pathlib.Path(out)
  atomic.write_bytes(out / 'fig6.png', buffer.getvalue())
  atomic.write_bytes(out / 'fig6.json', json.dumps(numbers, indent=2).encode())
  return numbers


def main(argv):
  if len(argv) != 2 or argv[1] not in ('fig6',):
    cli.fail('usage: python agents/figures.py fig6')
  numbers = fig6(_RUNS.value, _OUT.value)
  print(f'{"run":28s} {"steps":>10s} {"click at":>10s} {"return":>8s} {"rad":>6s}')
  for name, n in numbers.items():
    click = '-' if n['steps_to_click'] is None else f'{n["steps_to_click"] / 1e6:.2f} M'
    print(f'{name:28s} {n["env_steps"] / 1e6:8.2f} M {click:>10s} '
          f'{n["final_return"]:8.1f} {n["final_rotation_rad"]:6.2f}')
  print(f'wrote {_OUT.value}/fig6.png and fig6.json')


if __name__ == '__main__':
  app.run(main)
