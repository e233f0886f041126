"""The training and evaluation commands, end to end on a tiny budget, with real Ray workers."""

import csv
import dataclasses
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from agents.ppo import loading
from agents.ppo import run_logs
from dmgait import randomization as randomization_module
from dmgait import task as task_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TINY = ['--unroll_length', '256', '--num_minibatches', '2',
        '--checkpoint_every', '1', '--hidden_sizes', '32,32']


def run(script, *args):
  return subprocess.run([sys.executable, os.path.join(ROOT, 'agents', script), *args],
                        capture_output=True, text=True, cwd=ROOT,
                        env=dict(os.environ, PYTHONWARNINGS='ignore'))


def rows(run_dir):
  with open(os.path.join(run_dir, 'metrics.csv'), newline='') as f:
    return list(csv.DictReader(f))


@pytest.mark.parametrize('workers,init,task,randomization', [
    (1, 'fixed', 'gait_sphere_x', None), (2, 'sgs', 'gait_sphere_z', 'train')])
def test_smoke_run_writes_metrics_checkpoints_and_plot(tmp_path, workers, init, task,
                                                      randomization):
  run_dir = tmp_path / 'run'
  result = run('run_ppo.py', '--task', task, '--num_steps', str(1536), '--num_workers',
               str(workers), '--task_kwargs', json.dumps(dict(init=init)), '--run_dir',
               str(run_dir), *TINY, *(['--randomization', randomization] if randomization else []))
  assert result.returncode == 0, result.stderr[-3000:]
  metrics = rows(run_dir)
  assert [int(r['env_steps']) for r in metrics] == list(
      range(256 * workers, 1536 + 256 * workers - 1, 256 * workers))[:len(metrics)]
  assert int(metrics[-1]['env_steps']) >= 1536
  for column in ('episode_return', 'rotation_rad', 'rotation_fingertips_rad', 'drop_rate',
                 'regrasps', 'loss', 'approx_kl', 'entropy', 'steps_per_second'):
    assert metrics[-1][column] != ''
  assert os.listdir(run_dir / 'checkpoints')
  assert (run_dir / 'learning_curve.png').stat().st_size > 1000
  settings = json.loads((run_dir / 'config.json').read_text())
  assert settings['num_workers'] == workers and settings['task_kwargs']['init'] == init
  # A name is recorded as its ranges: what the run trained on, whatever the names become.
  assert settings['task_kwargs']['randomization'] == (
      randomization and {k: list(v) for k, v in randomization_module.NAMED[randomization].items()})
  # By default the finger-shared policy where the hand's symmetry holds, one MLP elsewhere.
  assert settings['ppo']['finger_shared'] == task.endswith('_z')
  assert settings['task_kwargs']['physics'] == dataclasses.asdict(task_module.PHYSICS)
  # Training's own defaults over the task's, recorded once (and SGS's only with SGS).
  assert settings['task_kwargs']['drop_penalty'] == loading.TRAINING_TASK_KWARGS['drop_penalty']
  assert settings['task_kwargs']['sector'] == (
      loading.TRAINING_TASK_KWARGS['sector'] if init == 'sgs' else None)


# With a policy lag the checkpoint holds the variables of the batch under way.
@pytest.mark.parametrize('policy_lag', ['0', '1'])
def test_resume_reproduces_the_uninterrupted_run(tmp_path, policy_lag):
  whole, split = tmp_path / 'whole', tmp_path / 'split'
  args = ['--num_workers', '2', '--policy_lag', policy_lag, *TINY]
  assert run('run_ppo.py', '--num_steps', '2560', '--run_dir', str(whole), *args).returncode == 0
  assert run('run_ppo.py', '--num_steps', '1536', '--run_dir', str(split), *args).returncode == 0
  resumed = run('run_ppo.py', '--num_steps', '2560', '--run_dir', str(split), '--resume', *args)
  assert resumed.returncode == 0, resumed.stderr[-3000:]
  assert len(rows(split)) == len(rows(whole)) == 5
  for a, b in zip(rows(whole), rows(split)):
    for column in ('env_steps', 'episode_return', 'loss', 'policy_loss', 'value_loss', 'approx_kl'):
      assert a[column] == b[column], (column, a['iteration'])


def test_evaluate_prints_physical_metrics_as_json(trained_run):
  result = run('evaluate.py', '--run', str(trained_run), '--episodes', '2', '--json',
               '--task_kwargs', json.dumps(dict(noise=dict(q=0.01), perturbation_force=0.5)),
               '--randomization', 'held_out')
  assert result.returncode == 0, result.stderr[-3000:]
  report = json.loads(result.stdout.strip().splitlines()[-1])
  for key in ('return_mean', 'rotation_rad_median', 'rotation_rad_mean',
              'rotation_fingertips_rad_median', 'rotation_fingertips_rad_mean', 'angvel_mean',
              'drop_rate', 'time_to_drop_s_mean', 'contacts_histogram', 'regrasps_median',
              'regrasps_mean'):
    assert key in report
  assert report['episodes'] == 2 and len(report['contacts_histogram']) == 6
  assert report['noise'] == dict(q=0.01) and report['perturbation_force'] == 0.5
  assert report['randomization'] == 'held_out'
  assert len(report['episode_rotation_rad']) == len(report['episode_dropped']) == 2
  assert list(report['rotation_rad_median_by_time']) == ['5', '10', '15', '20', '25', '30']
  assert sum(report['contacts_histogram']) == pytest.approx(1.0, abs=1e-3)


def test_a_run_with_a_privileged_value_and_a_finger_shared_policy_trains_and_evaluates(
    tmp_path):
  run_dir = tmp_path / 'run'
  result = run('run_ppo.py', '--num_steps', '512', '--num_workers', '1', '--run_dir',
               str(run_dir), '--privileged_value', '--finger_shared', '--finger_index', *TINY)
  assert result.returncode == 0, result.stderr[-3000:]
  ppo = json.loads((run_dir / 'config.json').read_text())['ppo']
  assert ppo['privileged_value'] and ppo['finger_shared'] and ppo['finger_index']
  result = run('evaluate.py', '--run', str(run_dir), '--episodes', '1', '--json')
  assert result.returncode == 0, result.stderr[-3000:]
  assert 'rotation_rad_median' in json.loads(result.stdout.strip().splitlines()[-1])


def test_a_run_with_wide_sectors_an_action_scale_physics_pushes_and_a_sink_cost_evaluates_as_trained(
    tmp_path):
  run_dir = tmp_path / 'run'
  result = run('run_ppo.py', '--num_steps', '512', '--num_workers', '1', '--run_dir',
               str(run_dir), '--task_kwargs', json.dumps(dict(
                   sector=np.deg2rad(72), action_scale=0.04, physics=dict(timestep=0.005),
                   perturbation_force=20, sink_cost=5, bank_size=50)), *TINY)
  assert result.returncode == 0, result.stderr[-3000:]
  recorded = json.loads((run_dir / 'config.json').read_text())['task_kwargs']
  physics = dict(dataclasses.asdict(task_module.PHYSICS), timestep=0.005)
  assert (recorded['sector'], recorded['action_scale'], recorded['physics']) == (
      pytest.approx(np.deg2rad(72)), 0.04, physics)
  settings = dict(task_kwargs=recorded)
  # Evaluation starts from the run's SGS, with the run's action bound and physics...
  evaluated = loading.task_kwargs(settings)
  assert {k: evaluated[k] for k in ('init', 'sector', 'action_scale', 'physics')} == dict(
      init='sgs', sector=pytest.approx(np.deg2rad(72)), action_scale=0.04, physics=physics)
  assert loading.task_kwargs(settings, 'fixed')['sector'] is None
  # ... without the 20 N pushes of its training episodes (out of every grasp) or
  # its sink cost, which shaped training alone: evaluation scores eq. 2.
  assert 'perturbation_force' not in evaluated and 'sink_cost' not in evaluated
  assert (recorded['perturbation_force'], recorded['sink_cost']) == (20, 5)
  assert [float(row['drop_rate']) for row in run_logs.read(run_dir / 'metrics.csv')] == [1.0, 1.0]
  result = run('evaluate.py', '--run', str(run_dir), '--episodes', '1', '--json')
  assert result.returncode == 0, result.stderr[-3000:]


def one_line_error(result, *fragments):
  assert result.returncode != 0
  assert 'Traceback' not in result.stderr
  lines = [l for l in result.stderr.strip().splitlines() if l.startswith('error:')]
  assert len(lines) == 1, result.stderr[-2000:]
  for fragment in fragments:
    assert fragment in lines[0]


def test_bad_input_gives_one_line_errors(tmp_path, trained_run):
  one_line_error(run('run_ppo.py', '--task', 'gait_cup_z', '--run_dir', str(tmp_path / 'a')),
                  "Unknown task 'gait_cup_z'")
  one_line_error(run('run_ppo.py', '--task_kwargs', '{"observations": ["q", "speed"]}',
                      '--run_dir', str(tmp_path / 'b')), "['speed']")
  one_line_error(run('run_ppo.py', '--task_kwargs', '{"action_scale": 0}', '--run_dir',
                      str(tmp_path / 'f')), 'action_scale must be > 0')
  one_line_error(run('run_ppo.py', '--task_kwargs', '{"colour": 1}', '--run_dir',
                      str(tmp_path / 'c')), "Unknown task_kwargs ['colour']")
  one_line_error(run('run_ppo.py', '--task_kwargs', 'init=fixed', '--run_dir',
                      str(tmp_path / 'd')), '--task_kwargs must be a JSON object')
  one_line_error(run('run_ppo.py', '--task', 'gait_sphere_x', '--finger_shared', '--run_dir',
                      str(tmp_path / 'g')), '--finger_shared needs a z-axis task')
  one_line_error(run('run_ppo.py', '--finger_index', '--nofinger_shared', '--run_dir',
                      str(tmp_path / 'h')), 'finger_index needs the finger-shared policy')
  one_line_error(run('run_ppo.py', '--task', 'gait_sphere_y', '--finger_index', '--run_dir',
                      str(tmp_path / 'i')), 'finger_index needs the finger-shared policy')
  one_line_error(run('run_ppo.py', '--policy_lag', '2', '--run_dir', str(tmp_path / 'j')),
                  'policy_lag must be 0 (collect, then learn) or 1')
  one_line_error(run('run_ppo.py', '--task_kwargs', '{"physics": {"timestep": 0.003}}',
                      '--run_dir', str(tmp_path / 'k')), 'physics timestep must divide')
  one_line_error(run('run_ppo.py', '--resume', '--run_dir', str(tmp_path / 'missing')),
                  'no run directory')
  one_line_error(run('evaluate.py', '--run', str(tmp_path / 'missing')), 'no run directory')
  one_line_error(run('run_ppo.py', '--num_workers', '0', '--run_dir', str(tmp_path / 'l')),
                 '--num_workers must be at least 1, got 0')
  one_line_error(run('run_ppo.py', '--num_workers', '-1', '--run_dir', str(tmp_path / 'm')),
                 '--num_workers must be at least 1, got -1')
  one_line_error(run('run_ppo.py', '--num_steps', '0', '--run_dir', str(tmp_path / 'n')),
                 '--num_steps must be at least 1, got 0')
  one_line_error(run('run_ppo.py', '--hand_orientation', 'left', '--run_dir', str(tmp_path / 'n')),
                 "--hand_orientation: Unknown hand_orientation 'left'; allowed: up, sideways")
  one_line_error(run('evaluate.py', '--run', str(trained_run), '--hand_orientation', '[1, 2]'),
                 '--hand_orientation: hand_orientation must be one of up')
  one_line_error(run('reorient.py', '--hand_orientation', '[[1, 2'), '--hand_orientation')
  one_line_error(run('reorient.py', '--tolerance', '0'), '--tolerance must be an angle in (0, pi)')
  one_line_error(run('reorient.py', '--settled_speed', '-1'), '--settled_speed must be > 0')
  one_line_error(run('run_ppo.py', '--resume', '--run_dir', str(trained_run),
                     '--hand_orientation', 'down'), 'is the run\'s own on --resume')
  one_line_error(run('run_ppo.py', '--resume', '--run_dir', str(trained_run),
                     '--randomization', 'train'), '--randomization is the run\'s own on --resume')
  one_line_error(run('run_ppo.py', '--task_kwargs', '{"randomization": {"mass": [1, 2]}}',
                     '--run_dir', str(tmp_path / 'r')), "Unknown randomization parameters ['mass']")
  assert not (tmp_path / 'l').exists() and not (tmp_path / 'n').exists()  # Before any work.
  # A resumed run keeps the budget it recorded (512 steps, all trained) unless given another.
  done = shutil.copytree(trained_run, tmp_path / 'done')
  one_line_error(run('run_ppo.py', '--resume', '--run_dir', str(done)),
                 'has trained 512 of --num_steps 512')
  one_line_error(run('run_ppo.py', '--resume', '--run_dir', str(done), '--num_steps', '256'),
                 'give a larger --num_steps')
  one_line_error(run('evaluate.py', '--run', str(trained_run), '--episodes', '0'),
                 '--episodes must be at least 1, got 0')
  one_line_error(run('evaluate.py', '--run', str(trained_run), '--video',
                     str(tmp_path / 'missing' / 'a.mp4')), 'no directory')
  one_line_error(run('reorient.py', '--episodes', '0'), '--episodes must be at least 1')
  # A run whose only checkpoint is corrupt.
  run_dir = tmp_path / 'corrupt'
  shutil.copytree(trained_run, run_dir)
  for checkpoint in (run_dir / 'checkpoints').iterdir():
    checkpoint.write_bytes(b'garbage')
  one_line_error(run('evaluate.py', '--run', str(run_dir)), 'corrupt')
  one_line_error(run('run_ppo.py', '--resume', '--run_dir', str(run_dir), *TINY), 'corrupt')
  (run_dir / 'config.json').write_text('{not json')
  one_line_error(run('evaluate.py', '--run', str(run_dir)), 'config.json is corrupt')
  one_line_error(run('run_ppo.py', '--run_dir', str(run_dir), '--num_steps', '256', *TINY),
                  'already holds a run')


def test_the_throughput_benchmark_times_the_update_alone():
  result = run('benchmark_throughput.py', '--update_only', '--iterations', '1', '--rounds', '2',
               '--unroll_length', '128', '--num_epochs', '2', '--num_minibatches', '2',
               '--hidden_sizes', '32,32')
  assert result.returncode == 0, result.stderr[-3000:]
  match = re.search(r"update of 256 samples \(2 workers' segments\), finger-shared policy, "
                    r'32-32 wide, 2 passes of 2 minibatches, on \d+ CPUs: ([\d.]+) ms wall, '
                    r'([\d.]+) ms CPU', result.stdout)
  assert match, result.stdout
  assert float(match.group(1)) > 0 and float(match.group(2)) > 0
  assert 'env steps/s' not in result.stdout  # No workers.


@pytest.mark.parametrize('policy_lag,task,rounds,two_nodes', [(0, 'gait_sphere_z', 2, False),
                                                             (1, 'gait_cylinder_x', 1, True)])
def test_the_throughput_benchmark_reports_both_settings_and_their_ratio(policy_lag, task, rounds,
                                                                       two_nodes):
  result = run('benchmark_throughput.py', '--task', task, '--iterations', '1',
               '--rounds', str(rounds),
               '--unroll_length', '128', '--num_epochs', '2', '--num_minibatches', '2',
               '--hidden_sizes', '32,32', '--policy_lag', str(policy_lag),
               '--two_nodes' if two_nodes else '--notwo_nodes')
  assert result.returncode == 0, result.stderr[-3000:]
  out = result.stdout
  # The policy run_ppo.py would train on the task: finger-shared about z only.
  policy = 'finger-shared policy' if task.endswith('_z') else 'one MLP'
  setting = (f'{task}, {os.cpu_count()} CPUs, {rounds} rounds of 1 iterations of 128 steps '
             f'per worker, '
             f'{policy}, 32-32 wide, 2 passes of 2 minibatches, policy lag {policy_lag}')
  assert setting + ':' in out
  rates = [float(m) for m in re.findall(r'(\d+) env steps/s, learner', out)]
  shares = [float(m) for m in re.findall(r'learner ([\d.]+)% of wall time', out)]
  assert len(rates) == 2 and all(r > 0 for r in rates)
  assert len(shares) == 2 and all(0 < s < 100 for s in shares)
  updates = [float(m) for m in re.findall(r'\(([\d.e-]+) s per iteration\)', out)]
  assert len(updates) == 2 and all(u > 0 for u in updates)
  idle = [float(m) for m in re.findall(r'workers idle ([\d.]+)%', out)]
  assert len(idle) == 2 and all(0 <= s < 100 for s in idle)
  for label in ('', 'collecting: '):
    match = re.search(f'  {label}' + r'2 workers / 1 worker = ([\d.]+) \(rounds: ([\d., ]+)\)', out)
    ratio, per_round = float(match.group(1)), [float(x) for x in match.group(2).split(', ')]
    # The median of each round's ratio, one per round.
    assert len(per_round) == rounds and all(x > 0 for x in per_round)
    assert ratio == pytest.approx(np.median(per_round), abs=0.01)
    if not label and rounds == 1:  # The rates are printed whole: their ratio within that.
      assert (rates[1] - 0.5) / (rates[0] + 0.5) - 0.01 <= ratio <= (
          (rates[1] + 0.5) / (rates[0] - 0.5) + 0.01)
  # The ceiling, the training rate against it, and an iteration's time in parts.
  ceiling = float(re.search(r'ceiling: +(\d+) env steps/s', out).group(1))
  match = re.search(r'training / ceiling = ([\d.]+) \(rounds: ([\d., ]+)\)', out)
  assert ceiling > 0 and 0 < float(match.group(1)) and len(match.group(2).split(', ')) == rounds
  parts = re.search(r'a 2-worker iteration: stepping at the ceiling ([\d.]+)%, the Acme loop, '
                    r'metrics and PPO bookkeeping (-?[\d.]+)%, (.*)', out)
  assert float(parts.group(1)) > 0  # A share of the time, measured: no bound on timings.
  assert ('the learner runs during collecting' in parts.group(3)) == bool(policy_lag)
  # Two nodes of one CPU each against one of two: the cluster path's cost.
  nodes = re.findall(r'2 workers on two 1-CPU nodes / on one 2-CPU node = ([\d.]+)', out)
  assert len(nodes) == (2 if two_nodes else 0) and all(float(x) > 0 for x in nodes)


def test_the_benchmark_refuses_bad_input_with_one_line_errors():
  one_line_error(run('benchmark_throughput.py', '--unroll_length', '100',
                      '--num_minibatches', '32'),
                  'workers x unroll_length (100) must divide into 32 minibatches')
  one_line_error(run('benchmark_throughput.py', '--task', 'gait_cup_z'),
                  "Unknown task 'gait_cup_z'")
  one_line_error(run('benchmark_throughput.py', '--task', 'gait_sphere_y', '--finger_shared'),
                  '--finger_shared needs a z-axis task', 'gait_sphere_y')


def test_workers_start_without_jax():
  """A worker imports only what it runs: its policy is numpy, and JAX takes seconds to import."""
  result = subprocess.run(
      [sys.executable, '-c', 'import sys; from agents.ppo import collection; '
       'print(sorted(m for m in ("jax", "haiku", "optax") if m in sys.modules))'],
      capture_output=True, text=True, cwd=ROOT)
  assert result.returncode == 0, result.stderr[-2000:]
  assert result.stdout.strip() == '[]'


def test_a_run_started_from_another_takes_its_learner_and_records_it(tmp_path, trained_run):
  source, started = trained_run, tmp_path / 'cube'
  # One iteration that learns nothing (a step size of 0): what it started from shows.
  result = run('run_ppo.py', '--task', 'gait_cube_z', '--num_steps', '1', '--num_workers', '1',
               '--run_dir', str(started), '--init_from', str(source), '--learning_rate', '0',
               '--hand_orientation', 'sideways', *TINY)
  assert result.returncode == 0, result.stderr[-2000:]
  _, _, theirs = loading.load_run(source)
  settings, _, ours = loading.load_run(started)
  assert settings['init_from'] == dict(run=str(source), task='gait_sphere_z', env_steps=512)
  assert settings['task_kwargs']['hand_orientation'] == 'sideways'  # Trained turned, recorded.
  assert ours['env_steps'] == 256  # Its own steps count from the start.
  mine, its = ours['learner']['state'][0], theirs['learner']['state'][0]
  for module in its:  # Its networks ...
    for name, value in its[module].items():
      if name != 'log_std':
        np.testing.assert_array_equal(mine[module][name], value)
  # ... with this run's initial exploration noise (it had learned its own).
  np.testing.assert_array_equal(mine['~']['log_std'], -1.0)
  assert not np.allclose(its['~']['log_std'], -1.0)
  # Its normaliser, and this run's one batch on top.
  assert ours['learner']['observation_statistics'][0] == (
      theirs['learner']['observation_statistics'][0] + 256)
  one_line_error(run('run_ppo.py', '--task', 'gait_cube_z', '--run_dir', str(tmp_path / 'a'),
                      '--init_from', str(source), *TINY[:-2], '--hidden_sizes', '16,16'),
                  'hidden_sizes [32, 32] against [16, 16]')
  one_line_error(run('run_ppo.py', '--run_dir', str(tmp_path / 'b'), '--init_from',
                      str(tmp_path / 'missing'), *TINY), '--init_from: no run directory')
