"""The figure commands, on the shipped runs' own metrics."""

import json
import math
import os
import shutil
import subprocess
import sys

from agents.ppo import run_logs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _figures(*args):
  return subprocess.run([sys.executable, os.path.join(ROOT, 'agents', 'figures.py'), *args],
                        capture_output=True, text=True, cwd=ROOT,
                        env=dict(os.environ, PYTHONWARNINGS='ignore'))


def test_fig6_plots_each_run_and_finds_its_click(tmp_path):
  runs = tmp_path / 'runs'
  for name in ('gait_sphere_z', 'gait_sphere_z_fixed'):
    (runs / name).mkdir(parents=True)
    shutil.copy(os.path.join(ROOT, 'runs', name, 'metrics.csv'), runs / name)
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 0, result.stderr[-2000:]
  assert (tmp_path / 'figures' / 'fig6.png').stat().st_size > 10000
  numbers = json.loads((tmp_path / 'figures' / 'fig6.json').read_text())
  assert set(numbers) == {'gait_sphere_z', 'gait_sphere_z_fixed'}
  rows = run_logs.read(runs / 'gait_sphere_z' / 'metrics.csv')
  rotation = run_logs.smooth([float(r['rotation_rad']) for r in rows])
  first = next(i for i, r in enumerate(rotation) if r >= 2 * math.pi)
  assert numbers['gait_sphere_z']['steps_to_click'] == int(rows[first]['env_steps'])
  assert rotation[first - 1] < 2 * math.pi  # Not before it.
  assert numbers['gait_sphere_z']['final_rotation_rad'] > 2 * math.pi
  assert 'gait_sphere_z_fixed' in result.stdout


def test_fig6_without_runs_is_a_one_line_error(tmp_path):
  result = _figures('fig6', '--runs', str(tmp_path))
  assert result.returncode == 2
  assert result.stderr.strip().startswith('error: no axis-policy runs')
  assert 'Traceback' not in result.stderr
  assert _figures('fig5').returncode == 2
