"""Take-over starts: the states a re-orientation hands an axis policy, mixed with SGS."""

import os
import subprocess
import sys

import numpy as np
import pytest

from agents.ppo import loading
from dmgait import grasp_bank
from dmgait import suite
from dmgait.initializers import settled_grasps
from dmgait.initializers import take_over_starts

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _record(make_env, path, task='reorient_cube', count=4):
  """A bank of states in motion: banked grasps with a known spin of the object."""
  env = make_env(task)
  env.reset()
  rows = []
  for i in range(count):
    env.task.initializer.restore(env.physics, i)
    env.physics.data.qvel[-3:] = (0.0, 0.0, 1.0 + i)  # The object's angular velocity.
    rows.append(settled_grasps.snapshot(env.physics, env.task.grasp_state))
  grasp_bank.write(path, take_over_starts.bank_key(env.physics.model.ptr),
                   settled_grasps.stack(rows, count))
  return np.stack([row['qvel'] for row in rows])


@pytest.mark.parametrize('fraction', [0.0, 0.5, 1.0])
def test_a_share_of_episodes_starts_from_the_recorded_take_overs(make_env, tmp_path, fraction):
  # Recorded in the reorient task, they serve the gait task: one model.
  path = tmp_path / 'cube_x.npz'
  spins = _record(make_env, path)
  env = make_env('gait_cube_x', takeovers=str(path), takeover_fraction=fraction)
  from_takeovers = 0
  for _ in range(40):
    env.reset()
    moving = np.all(np.isclose(spins, env.physics.data.qvel), axis=1)
    if moving.any():
      from_takeovers += 1
    else:  # Otherwise a settled SGS grasp.
      assert np.any(np.all(np.isclose(env.task.initializer.bank['qpos'],
                                      env.physics.data.qpos), axis=1))
  if fraction in (0.0, 1.0):
    assert from_takeovers == 40 * fraction
  else:
    assert 10 <= from_takeovers <= 30


def test_take_overs_of_another_object_or_no_file_say_how_to_record_them(make_env, tmp_path):
  path = tmp_path / 'sphere_x.npz'
  _record(make_env, path, task='reorient_sphere', count=1)
  for bank in (path, tmp_path / 'missing.npz'):
    env = make_env('gait_cube_x', takeovers=str(bank))
    with pytest.raises(ValueError, match='record them with: python agents/reorient.py '
                                         '--object cube --record_takeovers'):
      env.reset()


@pytest.mark.parametrize('kwargs,message', [
    (dict(takeover_fraction=0.5), 'takeover_fraction needs takeovers'),
    (dict(takeovers='x.npz', takeover_fraction=1.5), r'must be in \[0, 1\], got 1.5'),
    (dict(takeovers='x.npz', init='fixed'), "takeovers: not options for init='fixed'"),
])
def test_bad_take_over_options_say_what_is_allowed(kwargs, message):
  with pytest.raises(ValueError, match=message):
    suite.load('hand', 'gait_cube_x', task_kwargs=kwargs)


def test_a_run_trains_from_take_overs_and_evaluates_from_sgs(make_env, tmp_path):
  bank = tmp_path / 'cube_x.npz'
  _record(make_env, bank)
  run_dir = tmp_path / 'run'
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'agents', 'run_ppo.py'), '--task', 'gait_cube_x',
       '--takeovers', str(bank), '--takeover_fraction', '1', '--num_steps', '256',
       '--num_workers', '1', '--unroll_length', '256', '--num_minibatches', '2',
       '--noprogress', '--hidden_sizes', '32,32', '--run_dir', str(run_dir)],
      capture_output=True, text=True, cwd=ROOT, env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert result.returncode == 0, result.stderr[-3000:]
  settings, _, _ = loading.load_run(run_dir)
  assert loading.training_task_kwargs(settings)['takeovers'] == str(bank)
  assert loading.training_task_kwargs(settings)['takeover_fraction'] == 1.0
  assert 'takeovers' not in loading.task_kwargs(settings)


def test_reorient_records_the_state_at_each_switch_of_axis(tmp_path):
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'agents', 'reorient.py'), '--object', 'sphere',
       '--episodes', '2', '--sensing', 'object', '--seed', '5', '--record_takeovers',
       str(tmp_path), '--json'], capture_output=True, text=True, cwd=ROOT,
      env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert result.returncode == 0, result.stderr[-3000:]
  # The x policy takes over from z at least once in a re-orientation off the z axis.
  env = suite.load('hand', 'gait_sphere_x', task_kwargs=dict(
      takeovers=str(tmp_path / 'sphere_x.npz'), takeover_fraction=1.0, bank_size=4, random=0))
  env.reset()
  takeovers = env.task.initializer.takeovers
  assert len(takeovers['qpos']) >= 1 and f'{len(takeovers["qpos"])} take-overs' in result.stderr
  # Each is a grasp in motion, held by the hand.
  assert np.all(np.abs(takeovers['qvel']).max(axis=1) > 0)
  assert np.all(takeovers['contacts'] >= 1)
