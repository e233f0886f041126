"""Training on a Ray cluster: two nodes of one CPU each, every address 127.0.0.1, started
by the real `ray start` with a token, and one-line errors for a cluster that is not
there, refuses the token, or cannot place the workers."""

import os
import pathlib
import shutil
import socket
import subprocess
import sys
import tempfile
import time

import pytest

from agents.ppo import cluster
from tests import test_run_ppo


@pytest.fixture(scope='module')
def two_nodes():
  """A Ray cluster of two nodes with one CPU each, on the loopback address."""
  with cluster.loopback_cluster(2) as address:
    yield address


def _free_port():
  with socket.socket() as s:
    s.bind(('127.0.0.1', 0))
    return s.getsockname()[1]


@pytest.fixture(scope='module')
def cli_cluster():
  """A head node and a worker node of one CPU each, started by `ray start` as docs/training.md says.

  With a token, as a user's machine has once any Ray ran there; yields the
  address and the environment (its home) that holds the token. Its processes
  carry its own temp dir, so stopping them leaves any other Ray alone.
  """
  # Short: pytest's temp paths can pass the 107 bytes Ray's socket paths may have.
  root = pathlib.Path(tempfile.mkdtemp(prefix='dmgait-ray-'))
  env = dict(os.environ, HOME=str(root / 'home'), PYTHONWARNINGS='ignore')
  ray = [os.path.join(os.path.dirname(sys.executable), 'ray')]
  subprocess.run(ray + ['get-auth-token', '--generate'], env=env, check=True,
                 capture_output=True)
  address = f'127.0.0.1:{_free_port()}'
  common = ['--node-ip-address=127.0.0.1', '--num-cpus=1', f'--temp-dir={root / "ray"}',
            '--disable-usage-stats']
  nodes = dict(env, RAY_AUTH_MODE='token')  # docs/training.md's recipe, on every node.
  try:
    for args in (['--head', f'--port={address.split(":")[1]}', '--include-dashboard=false'],
                 [f'--address={address}']):
      started = subprocess.run(ray + ['start', *args, *common], env=nodes, capture_output=True,
                               text=True, timeout=120)
      assert started.returncode == 0, started.stderr[-3000:]
    yield address, env
  finally:
    _stop(str(root / 'ray'))
    shutil.rmtree(root, ignore_errors=True)


def _stop(pattern, grace_s=10.0):
  """Ends the processes whose command line holds `pattern`: politely, then for sure."""
  subprocess.run(['pkill', '-f', pattern], check=False)
  deadline = time.time() + grace_s
  while time.time() < deadline and subprocess.run(['pgrep', '-f', pattern],
                                                  capture_output=True).returncode == 0:
    time.sleep(0.2)
  subprocess.run(['pkill', '-9', '-f', pattern], check=False)


def test_a_run_joins_a_cli_cluster_with_its_token_and_collects_on_both_nodes(
    tmp_path, cli_cluster):
  address, env = cli_cluster
  run_dir = tmp_path / 'run'
  result = subprocess.run(
      [sys.executable, os.path.join(test_run_ppo.ROOT, 'agents', 'run_ppo.py'), '--ray_address',
       address, '--num_steps', '1536', '--num_workers', '2', '--run_dir', str(run_dir),
       *test_run_ppo.TINY], capture_output=True, text=True, cwd=test_run_ppo.ROOT, env=env)
  assert result.returncode == 0, result.stderr[-3000:]
  rows = test_run_ppo.rows(run_dir)
  assert [int(r['env_steps']) for r in rows] == [512, 1024, 1536]
  assert all(r['worker_nodes'] == '2' for r in rows)  # One worker on each node.
  assert all(r['episode_return'] != '' and r['loss'] != '' for r in rows)
  assert sorted(p.name for p in (run_dir / 'checkpoints').iterdir())[-1] == (
      'checkpoint_0000003.npz')


def test_more_workers_than_the_cluster_has_cpus_is_one_line_error(tmp_path, two_nodes):
  test_run_ppo.one_line_error(
      test_run_ppo.run('run_ppo.py', '--ray_address', two_nodes, '--num_workers', '3',
                       '--run_dir', str(tmp_path / 'run'), *test_run_ppo.TINY),
      '3 workers need 3 CPUs', 'has 2')


@pytest.mark.parametrize('address,fragment', [
    ('127.0.0.1:1', 'no Ray cluster answers at 127.0.0.1:1'),
    ('nowhere', '--ray_address must be host:port')])
def test_a_cluster_that_is_not_there_is_a_one_line_error(tmp_path, address, fragment):
  result = test_run_ppo.run('run_ppo.py', '--ray_address', address, '--run_dir',
                            str(tmp_path / 'run'), *test_run_ppo.TINY)
  test_run_ppo.one_line_error(result, fragment)  # pylint: disable=protected-access
  assert result.returncode == 2


def test_a_cli_cluster_refuses_a_wrong_token_in_one_line_that_says_what_to_set(
    tmp_path, cli_cluster):
  address, env = cli_cluster
  result = subprocess.run(
      [sys.executable, os.path.join(test_run_ppo.ROOT, 'agents', 'run_ppo.py'), '--ray_address',
       address, '--num_workers', '2', '--run_dir', str(tmp_path / 'run')],
      capture_output=True, text=True, cwd=test_run_ppo.ROOT,
      env=dict(env, RAY_AUTH_TOKEN='0' * 64))
  assert result.returncode == 2
  assert result.stderr.strip().splitlines() == [
      f'error: the Ray cluster at {address} did not let this process join (Failed to connect '
      f'to Ray cluster at {address}); ' + cluster._NEEDS_TOKEN]  # pylint: disable=protected-access
