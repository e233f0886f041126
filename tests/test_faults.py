"""Faults a long run survives: a diverging simulation, a killed worker, kill -9 of the
whole run at random moments, Ctrl-C, and a second run into its directory."""

import os
import random
import signal
import subprocess
import sys
import time

import jax
import numpy as np
import pytest

from agents.ppo import checkpoints
from agents.ppo import collection
from agents.ppo import config as config_module
from agents.ppo import loading
from agents.ppo import networks
from agents.ppo import normalization
from tests import test_run_ppo

ARGS = ['--num_workers', '2', *test_run_ppo.TINY]
COMPARED = ('env_steps', 'episode_return', 'rotation_rad', 'loss', 'policy_loss', 'approx_kl')


def _variables(config, size=65, actions=15):
  nets = networks.make_networks(actions, config.hidden_sizes, config.initial_log_std)
  params = nets.init(jax.random.PRNGKey(0), np.zeros(size, np.float32))
  return dict(params=jax.device_get(params), return_statistics=None,
              observation_statistics=normalization.RunningStatistics.zeros(size))


def test_a_diverging_simulation_ends_its_episode_and_the_worker_goes_on():
  # A 1e12 N push makes MuJoCo's accelerations blow up at the first step of every episode.
  config = config_module.PPOConfig(unroll_length=40, hidden_sizes=(16, 16))
  worker = collection.Worker('gait_sphere_z', dict(init='fixed', perturbation_force=1e12),
                             config, seed=0, index=0)
  result = worker.collect(_variables(config), iteration=0)
  segment, episodes = result['segment'], result['episodes']
  assert len(segment['reward']) == 40  # The segment is whole...
  assert episodes and all(e['diverged'] for e in episodes)  # ... of diverged episodes,
  assert segment['end'].sum() == len(episodes)  # each a termination
  assert not any(e['dropped'] for e in episodes)  # (not a drop) ...
  for key in ('observation', 'reward', 'log_prob', 'value'):
    assert np.isfinite(segment[key]).all(), key  # ... with nothing non-finite learned.
  assert all(r == 0.0 for r, end in zip(segment['reward'], segment['end']) if end)
  # Without the push the same worker's episodes run on.
  calm = collection.Worker('gait_sphere_z', dict(init='fixed'), config, seed=0, index=0)
  assert not calm.collect(_variables(config), iteration=0)['episodes']


def _start(run_dir, *args):
  return subprocess.Popen(
      [sys.executable, os.path.join(test_run_ppo.ROOT, 'agents', 'run_ppo.py'),
       '--run_dir', str(run_dir), *args], cwd=test_run_ppo.ROOT, start_new_session=True,
      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
      env=dict(os.environ, PYTHONWARNINGS='ignore'))


def _descendants(pid):
  """The pids of `pid`'s descendants, from /proc."""
  children = {}
  for entry in os.listdir('/proc'):
    if entry.isdigit():
      try:
        with open(f'/proc/{entry}/stat') as f:
          parent = int(f.read().rsplit(')', 1)[1].split()[1])
      except (OSError, IndexError, ValueError):
        continue
      children.setdefault(parent, []).append(int(entry))
  found, stack = [], [pid]
  while stack:
    for child in children.get(stack.pop(), []):
      found.append(child)
      stack.append(child)
  return found


def _command(pid):
  try:
    with open(f'/proc/{pid}/cmdline', 'rb') as f:
      return f.read().replace(b'\0', b' ').decode()
  except OSError:
    return ''


def _wait_for_rows(run_dir, count, process, timeout=300):
  deadline = time.time() + timeout
  while time.time() < deadline and process.poll() is None:
    if (run_dir / 'metrics.csv').exists() and len(test_run_ppo.rows(run_dir)) >= count:
      return
    time.sleep(0.2)
  raise AssertionError(f'no {count} rows: {process.poll()} {process.stderr.read()[-2000:]}')


@pytest.fixture(scope='module')
def uninterrupted(tmp_path_factory):
  """The rows of a run nothing disturbed, 3,072 steps."""
  run_dir = tmp_path_factory.mktemp('whole') / 'run'
  result = test_run_ppo.run('run_ppo.py', '--num_steps', '3072', '--run_dir', str(run_dir),
                            *ARGS)
  assert result.returncode == 0, result.stderr[-3000:]
  return test_run_ppo.rows(run_dir)


def _assert_same_rows(rows, expected):
  assert len(rows) == len(expected) == 6
  for a, b in zip(rows, expected):
    for column in COMPARED:
      assert a[column] == b[column], (column, a['iteration'])


def test_a_killed_worker_is_replaced_and_the_run_learns_what_it_would_have(
    tmp_path, uninterrupted):
  run_dir = tmp_path / 'run'
  process = _start(run_dir, '--num_steps', '3072', *ARGS)
  _wait_for_rows(run_dir, 2, process)
  workers = [p for p in _descendants(process.pid) if 'ray::Worker' in _command(p)]
  assert len(workers) == 2, [_command(p) for p in _descendants(process.pid)]
  os.kill(workers[0], signal.SIGKILL)
  _, stderr = process.communicate(timeout=300)
  assert process.returncode == 0, stderr[-3000:]
  rows = test_run_ppo.rows(run_dir)
  assert sum(int(r['worker_restarts']) for r in rows) == 1
  assert 'starting a replacement' in stderr
  _assert_same_rows(rows, uninterrupted)  # No step lost, none learned twice.


def test_kill_9_at_random_moments_then_resume_continues_the_run_exactly(
    tmp_path, uninterrupted):
  run_dir = tmp_path / 'run'
  rng = random.Random(0)
  for kill in range(3):
    args = ['--num_steps', '3072', *ARGS] + (['--resume'] if kill else [])
    process = _start(run_dir, *args)
    _wait_for_rows(run_dir, 1 + kill, process)
    time.sleep(rng.uniform(0.0, 1.5))  # Within an iteration, a checkpoint write, or a plot.
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
  process = _start(run_dir, '--resume', '--num_steps', '3072', *ARGS)
  _, stderr = process.communicate(timeout=300)
  assert process.returncode == 0, stderr[-3000:]
  _assert_same_rows(test_run_ppo.rows(run_dir), uninterrupted)


def test_a_run_stopped_before_its_first_checkpoint_starts_again_on_resume(tmp_path):
  run_dir = tmp_path / 'run'
  args = ['--num_steps', '1024', '--num_workers', '1', *test_run_ppo.TINY]
  assert test_run_ppo.run('run_ppo.py', '--run_dir', str(run_dir), *args).returncode == 0
  expected = test_run_ppo.rows(run_dir)
  for checkpoint in (run_dir / 'checkpoints').iterdir():  # As if killed before the first.
    checkpoint.unlink()
  result = test_run_ppo.run('run_ppo.py', '--run_dir', str(run_dir), '--resume', *args)
  assert result.returncode == 0, result.stderr[-3000:]
  rows = test_run_ppo.rows(run_dir)
  assert [r['env_steps'] for r in rows] == [r['env_steps'] for r in expected]
  assert [r['loss'] for r in rows] == [r['loss'] for r in expected]


def test_ctrl_c_checkpoints_its_iteration_and_resume_continues_the_run_exactly(
    tmp_path, uninterrupted):
  run_dir = tmp_path / 'run'
  args = ['--num_steps', '3072', *ARGS, '--checkpoint_every', '100']
  process = _start(run_dir, *args)
  _wait_for_rows(run_dir, 2, process)
  os.killpg(process.pid, signal.SIGINT)  # What a terminal's Ctrl-C sends.
  _, stderr = process.communicate(timeout=300)
  assert process.returncode == 130, stderr[-3000:]
  assert 'Traceback' not in stderr
  stopped = len(test_run_ppo.rows(run_dir))
  last = stderr.strip().splitlines()[-1]
  assert f'checkpointed iteration {stopped}; ' in last and f'--run_dir {run_dir} --resume' in last
  assert checkpoints.list_checkpoints(run_dir / 'checkpoints')[-1].name == (
      f'checkpoint_{stopped:07d}.npz')
  process = _start(run_dir, '--resume', *args)
  _, stderr = process.communicate(timeout=300)
  assert process.returncode == 0, stderr[-3000:]
  _assert_same_rows(test_run_ppo.rows(run_dir), uninterrupted)


def test_one_run_owns_its_directory_and_a_killed_one_leaves_it_free(tmp_path):
  run_dir = tmp_path / 'run'
  args = ['--num_workers', '1', *test_run_ppo.TINY]
  first = _start(run_dir, '--num_steps', '1000000', *args)
  _wait_for_rows(run_dir, 2, first)
  for more in (['--resume'], []):
    test_run_ppo.one_line_error(
        test_run_ppo.run('run_ppo.py', '--run_dir', str(run_dir), *more, *args),
        f'belongs to a run in progress (pid {first.pid} on')
  os.killpg(first.pid, signal.SIGKILL)
  first.wait()
  # What a killed run leaves: its lock file, a file half written, half a row.
  (run_dir / 'checkpoints' / 'checkpoint_0000099.npz3fz8.tmp').write_bytes(b'half')
  rows = test_run_ppo.rows(run_dir)
  with open(run_dir / 'metrics.csv', 'a') as f:
    f.write(f'{len(rows) + 1},12')
  trained = loading.load_run(run_dir)[2]['env_steps']
  result = test_run_ppo.run('run_ppo.py', '--run_dir', str(run_dir), '--resume',
                            '--num_steps', str(trained + 256), *args)  # One iteration more.
  assert result.returncode == 0, result.stderr[-3000:]
  assert not list(run_dir.glob('**/*.tmp'))
  kept = test_run_ppo.rows(run_dir)
  assert [int(r['iteration']) for r in kept] == list(range(1, len(kept) + 1))
  assert len(kept) >= len(rows) - 1 and all(None not in r.values() for r in kept)
