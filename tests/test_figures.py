"""The figure commands, on the shipped runs' own metrics."""

import json
import math
import os
import shutil
import subprocess
import sys

import pytest

from agents.ppo import run_logs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _figures(*args):
  return subprocess.run([sys.executable, os.path.join(ROOT, 'agents', 'figures.py'), *args],
                        capture_output=True, text=True, cwd=ROOT,
                        env=dict(os.environ, PYTHONWARNINGS='ignore'))


def test_the_click_is_past_any_twist_and_a_turn_per_30_s():
  for seconds in (2.5, 5, 10, 30):  # A twist-and-hold turns the object about 2 rad.
    assert run_logs.click_threshold(seconds) > 2.5
  assert run_logs.click_threshold(30) == pytest.approx(2 * math.pi)
  assert run_logs.click_threshold(60) == pytest.approx(4 * math.pi)


def test_fig6_plots_each_run_and_finds_its_click(tmp_path):
  runs = tmp_path / 'runs'
  for name in ('gait_sphere_z', 'fixed/gait_sphere_z'):
    (runs / name).mkdir(parents=True)
    for file in ('metrics.csv', 'config.json'):
      shutil.copy(os.path.join(ROOT, 'runs', name, file), runs / name)
  shutil.copy(os.path.join(ROOT, 'runs', 'gait_sphere_z', 'evaluation.json'), runs / 'gait_sphere_z')
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 0, result.stderr[-2000:]
  assert (tmp_path / 'figures' / 'fig6.png').stat().st_size > 10000
  numbers = json.loads((tmp_path / 'figures' / 'fig6.json').read_text())
  assert set(numbers) == {'gait_sphere_z', 'fixed/gait_sphere_z'}
  shipped = numbers['gait_sphere_z']
  settings = json.loads((runs / 'gait_sphere_z' / 'config.json').read_text())
  seconds = settings['ppo'].get('training_episode_seconds') or 30.0
  assert shipped['training_episode_seconds'] == seconds
  assert shipped['click_rad'] == run_logs.click_threshold(seconds)
  rows = run_logs.read(runs / 'gait_sphere_z' / 'metrics.csv')
  rotation = run_logs.smooth([float(r['rotation_rad']) for r in rows])
  first = next(i for i, r in enumerate(rotation) if r >= shipped['click_rad'])
  assert shipped['steps_to_click'] == int(rows[first]['env_steps'])
  assert rotation[first - 1] < shipped['click_rad']  # Not before it.
  assert shipped['final_rotation_rad'] > shipped['click_rad']
  # The results table: the run's evaluation beside the paper's click.
  evaluation = json.loads((runs / 'gait_sphere_z' / 'evaluation.json').read_text())
  assert shipped['evaluation']['rotation_rad_median'] == evaluation['rotation_rad_median']
  assert shipped['paper_click_steps_m'] == [3, 4]
  assert shipped['wall_clock_s'] == float(rows[-1]['wall_time_s'])
  [row] = [line for line in result.stdout.splitlines() if line.startswith('| `gait_sphere_z`')]
  assert f'{evaluation["rotation_rad_median"]:.2f} / ' in row and '(3–4 M)' in row
  [row] = [line for line in result.stdout.splitlines() if '`fixed/gait_sphere_z`' in line]
  assert 'not evaluated' in row and numbers['fixed/gait_sphere_z']['paper_click_steps_m'] is None
  assert shipped['seeds'] == dict(tried=[0], found=[0])
  # Another seed of the same settings that did not find the gait counts as tried.
  other = runs / 'seeds' / 'gait_sphere_z' / 'seed_1'
  other.mkdir(parents=True)
  (other / 'config.json').write_text(json.dumps(dict(settings, seed=1)))
  (other / 'evaluation.json').write_text(json.dumps(dict(evaluation, rotation_rad_median=2.0)))
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  seeds = json.loads((tmp_path / 'figures' / 'fig6.json').read_text())['gait_sphere_z']['seeds']
  assert seeds == dict(tried=[0, 1], found=[0])
  assert '| 1 of 2 |' in result.stdout
  # A run started from another's policy counts that one's steps too.
  (runs / 'gait_icosahedron_z').mkdir()
  shutil.copy(runs / 'gait_sphere_z' / 'metrics.csv', runs / 'gait_icosahedron_z')
  (runs / 'gait_icosahedron_z' / 'config.json').write_text(json.dumps(dict(
      settings, task='gait_icosahedron_z',
      init_from=dict(run='runs/gait_sphere_z', task='gait_sphere_z', env_steps=10**6))))
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 0, result.stderr[-2000:]
  started = json.loads((tmp_path / 'figures' / 'fig6.json').read_text())['gait_icosahedron_z']
  assert started['steps_to_click'] == shipped['steps_to_click'] + 10**6
  assert started['env_steps'] == shipped['env_steps'] + 10**6
  assert started['init_from'] == 'gait_sphere_z' and shipped['init_from'] is None
  assert "(6 M), from gait_sphere_z's" in result.stdout
  # ... and the steps of the run that one started from, in turn.
  (runs / 'gait_cube_z').mkdir()
  shutil.copy(runs / 'gait_sphere_z' / 'metrics.csv', runs / 'gait_cube_z')
  (runs / 'gait_cube_z' / 'config.json').write_text(json.dumps(dict(
      settings, task='gait_cube_z',
      init_from=dict(run='runs/gait_icosahedron_z', task='gait_icosahedron_z',
                     env_steps=2 * 10**6))))
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 0, result.stderr[-2000:]
  chained = json.loads((tmp_path / 'figures' / 'fig6.json').read_text())['gait_cube_z']
  assert chained['steps_to_click'] == shipped['steps_to_click'] + 3 * 10**6
  # A source one level down is named by its path within the runs.
  (runs / 'old').mkdir()
  shutil.move(runs / 'gait_icosahedron_z', runs / 'old' / 'gait_icosahedron_z')
  (runs / 'gait_cube_z' / 'config.json').write_text(json.dumps(dict(
      settings, task='gait_cube_z', init_from=dict(
          run='runs/old/gait_icosahedron_z', task='gait_icosahedron_z', env_steps=2 * 10**6))))
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 0, result.stderr[-2000:]
  assert "from old/gait_icosahedron_z's" in result.stdout
  shutil.rmtree(runs / 'old')
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 2
  assert 'gait_icosahedron_z, which a run started from, is not a run' in result.stderr
  shutil.rmtree(runs / 'gait_cube_z')
  (runs / 'gait_sphere_z' / 'config.json').unlink()
  result = _figures('fig6', '--runs', str(runs), '--out', str(tmp_path / 'figures'))
  assert result.returncode == 2
  assert 'gait_sphere_z is not a run of run_ppo.py' in result.stderr


def test_fig6_without_runs_is_a_one_line_error(tmp_path):
  result = _figures('fig6', '--runs', str(tmp_path))
  assert result.returncode == 2
  assert result.stderr.strip().startswith('error: no axis-policy runs')
  assert 'Traceback' not in result.stderr
  assert _figures('fig5').returncode == 2


def _linked_runs(tmp_path, *names):
  runs = tmp_path / 'runs'
  runs.mkdir()
  for name in names:
    (runs / name).parent.mkdir(parents=True, exist_ok=True)
    os.symlink(os.path.join(ROOT, 'runs', name), runs / name)
  return runs


def test_fig7_and_fig8_evaluate_the_shipped_policy_as_evaluate_does(tmp_path):
  runs = _linked_runs(tmp_path, 'gait_sphere_z')
  out = tmp_path / 'figures'
  result = _figures('fig7', '--runs', str(runs), '--out', str(out), '--levels', '2',
                    '--episodes', '1', '--processes', '1')
  assert result.returncode == 0, result.stderr[-2000:]
  robustness = json.loads((out / 'fig7.json').read_text())['runs']['gait_sphere_z']
  assert set(robustness) == {'q', 'c', 't_n', 'f_obj'}
  undisturbed = {sweep['rotation_rad_median'][0] for sweep in robustness.values()}
  assert len(undisturbed) == 1  # Every sweep starts from the same undisturbed evaluation.
  assert robustness['q']['levels'] == [0.0, 0.1]
  assert robustness['c']['levels'] == [0.0, 0.01]
  # 10 mm of contact noise and a 2 N push are felt: the policy turns less.
  for name in ('c', 'f_obj'):
    assert robustness[name]['rotation_rad_median'][1] < robustness[name]['rotation_rad_median'][0]
  evaluated = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'agents', 'evaluate.py'), '--run',
       str(runs / 'gait_sphere_z'), '--episodes', '1', '--json'],
      capture_output=True, text=True, cwd=ROOT, env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert evaluated.returncode == 0, evaluated.stderr[-2000:]
  assert json.loads(evaluated.stdout)['rotation_rad_median'] == undisturbed.pop()
  assert (out / 'fig7.png').stat().st_size > 10000

  result = _figures('fig8', '--runs', str(runs), '--out', str(out), '--episodes', '1',
                    '--processes', '2')
  assert result.returncode == 0, result.stderr[-2000:]
  transfer = json.loads((out / 'fig8.json').read_text())
  assert transfer['objects'][0] == 'sphere'
  trained = transfer['sets']['all feedback']
  assert trained['runs'] == ['gait_sphere_z']
  assert trained['transfer_scores'][0][0] == 1.0
  assert trained['radians'][0][0] == robustness['q']['rotation_rad_median'][0]
  assert trained['returns'][1:] == [None] * 4  # No policy of the other objects.
  assert transfer['sets']['without q_d']['runs'] == []
  assert 'not trained' in result.stdout



def test_orientation_evaluates_both_mountings_of_a_policy_as_evaluate_does(tmp_path):
  runs = _linked_runs(tmp_path, 'gait_sphere_z', 'any_orientation/gait_sphere_z')
  out = tmp_path / 'figures'
  result = _figures('orientation', '--runs', str(runs), '--out', str(out), '--tilts', '180',
                    '--episodes', '1', '--processes', '2')
  assert result.returncode == 0, result.stderr[-2000:]
  numbers = json.loads((out / 'orientation.json').read_text())
  assert list(numbers['runs']) == ['gait_sphere_z', 'any_orientation/gait_sphere_z']
  assert numbers['tilts_deg'] == [180.0]
  evaluated = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'agents', 'evaluate.py'), '--run',
       str(runs / 'any_orientation/gait_sphere_z'), '--episodes', '1', '--hand_orientation',
       'down', '--json'],
      capture_output=True, text=True, cwd=ROOT, env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert evaluated.returncode == 0, evaluated.stderr[-2000:]
  palm_down = numbers['runs']['any_orientation/gait_sphere_z']
  assert palm_down['rotation_rad_median'] == [json.loads(evaluated.stdout)['rotation_rad_median']]
  assert (out / 'orientation.png').stat().st_size > 10000
  assert 'any_orientation/gait_sphere_z' in result.stdout
  for tilts in ('200', 'up'):
    refused = _figures('orientation', '--runs', str(runs), '--out', str(out), '--tilts', tilts)
    assert refused.returncode == 2 and '--tilts must be degrees in [0, 180]' in refused.stderr


def test_randomization_evaluates_each_policy_under_each_range_as_evaluate_does(tmp_path):
  runs = _linked_runs(tmp_path, 'gait_cube_z', 'randomized/gait_cube_z')
  out = tmp_path / 'figures'
  result = _figures('randomization', '--runs', str(runs), '--out', str(out), '--episodes', '1',
                    '--processes', '2')
  assert result.returncode == 0, result.stderr[-2000:]
  numbers = json.loads((out / 'randomization.json').read_text())
  assert list(numbers['runs']) == ['gait_cube_z', 'randomized/gait_cube_z']
  assert numbers['randomizations'] == ['none', 'train', 'held_out']
  evaluated = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'agents', 'evaluate.py'), '--run',
       str(runs / 'randomized/gait_cube_z'), '--episodes', '1', '--randomization', 'held_out',
       '--json'],
      capture_output=True, text=True, cwd=ROOT, env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert evaluated.returncode == 0, evaluated.stderr[-2000:]
  randomized = numbers['runs']['randomized/gait_cube_z']['rotation_rad_median']
  assert randomized[2] == json.loads(evaluated.stdout)['rotation_rad_median']
  assert len(set(randomized)) == 3  # Each range draws other physics.
  assert (out / 'randomization.png').stat().st_size > 10000
  refused = _figures('randomization', '--runs', str(tmp_path / 'none'), '--out', str(out))
  assert refused.returncode == 2 and 'no z-axis runs in' in refused.stderr

def _copy_run(source, target, observations=None, **settings):
  """A run's metrics and config (changed by `settings`, and its observations) copied to `target`."""
  target.mkdir(parents=True)
  shutil.copy(os.path.join(ROOT, 'runs', source, 'metrics.csv'), target)
  saved = json.loads(open(os.path.join(ROOT, 'runs', source, 'config.json')).read())
  if observations:
    saved['task_kwargs']['observations'] = observations
  (target / 'config.json').write_text(json.dumps(dict(saved, **settings)))


def test_fig9_draws_each_ablation_by_its_stages_and_checks_what_they_saw(tmp_path):
  runs, out = tmp_path / 'runs', tmp_path / 'figures'
  # #1 is the shipped sphere run, then the cube from it; #7 trained its sphere stage only.
  _copy_run('gait_sphere_z', runs / 'gait_sphere_z')
  _copy_run('gait_sphere_z', runs / 'gait_cube_z', task='gait_cube_z',
            init_from=dict(run='runs/gait_sphere_z', task='gait_sphere_z', env_steps=5_000_000))
  _copy_run('gait_sphere_z', runs / 'ablations' / '7' / 'sphere', observations=['q', 'c', 'n_hat'])
  result = _figures('fig9', '--runs', str(runs), '--out', str(out))
  assert result.returncode == 0, result.stderr[-2000:]
  numbers = json.loads((out / 'fig9.json').read_text())
  assert set(numbers) == {'1', '7'}
  sphere, cube = numbers['1']['stages']['gait_sphere_z'], numbers['1']['stages']['gait_cube_z']
  # The cube's steps count the sphere's before them.
  assert cube['steps_to_click'] == sphere['steps_to_click'] + 5_000_000
  assert list(numbers['7']['stages']) == ['gait_sphere_z']
  # What is not trained is named with the command that trains it.
  assert ('''--task_kwargs '{"observations": ["q", "c", "n_hat"]}' --init_from '''
          'runs/ablations/7/sphere --num_steps 3000000 --run_dir runs/ablations/7/cube'
          ) in result.stdout
  assert ('''--task gait_sphere_z --task_kwargs '{"observations": ["q", "t_n"]}' '''
          '--num_steps 5000000 --run_dir runs/ablations/9/sphere &&') in result.stdout
  # A stage that saw other observations, or did not start from the stage before it, is refused.
  _copy_run('gait_sphere_z', runs / 'ablations' / '7' / 'cube', task='gait_cube_z',
            observations=['q', 'c', 'n_hat'])
  result = _figures('fig9', '--runs', str(runs), '--out', str(out))
  assert result.returncode == 2
  assert "stages trained on ['gait_cube_z'], but its stages are" in result.stderr
  _copy_run('gait_sphere_z', runs / 'ablations' / '2' / 'sphere', observations=['q', 'q_d'])
  result = _figures('fig9', '--runs', str(runs), '--out', str(out))
  assert result.returncode == 2
  assert 'trained with observations q,q_d, but ablation #2 is q,q_d,c,t_n' in result.stderr
  result = _figures('fig9', '--runs', str(tmp_path / 'empty'), '--out', str(out))
  assert result.returncode == 2 and 'no ablation runs' in result.stderr


def test_fig7_without_runs_is_a_one_line_error(tmp_path):
  result = _figures('fig7', '--runs', str(tmp_path))
  assert result.returncode == 2
  assert result.stderr.strip().startswith('error: no z-axis runs of the cube or the sphere')
