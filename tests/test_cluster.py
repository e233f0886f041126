"""Training on a Ray cluster: two nodes of one CPU each, every address 127.0.0.1, and
one-line errors for a cluster that is not there or cannot place the workers."""

import pytest

from agents.ppo import cluster
from tests import test_run_ppo


@pytest.fixture(scope='module')
def two_nodes():
  """A Ray cluster of two nodes with one CPU each, on the loopback address."""
  with cluster.loopback_cluster(2) as address:
    yield address


def test_a_run_on_a_two_node_cluster_collects_on_both_and_checkpoints(tmp_path, two_nodes):
  assert two_nodes.startswith('127.0.0.1:')
  run_dir = tmp_path / 'run'
  result = test_run_ppo.run('run_ppo.py', '--ray_address', two_nodes, '--num_steps', '1536',
                            '--num_workers', '2', '--run_dir', str(run_dir), *test_run_ppo.TINY)
  assert result.returncode == 0, result.stderr[-3000:]
  rows = test_run_ppo.rows(run_dir)
  assert [int(r['env_steps']) for r in rows] == [512, 1024, 1536]
  assert all(r['worker_nodes'] == '2' for r in rows)  # One worker on each node.
  assert all(r['episode_return'] != '' and r['loss'] != '' for r in rows)
  assert sorted(p.name for p in (run_dir / 'checkpoints').iterdir())[-1] == (
      'checkpoint_0000003.pkl')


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
