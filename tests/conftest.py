"""Shared fixtures: a private grasp-bank cache and small banks, so tests build fast."""

import os

os.environ.setdefault('MUJOCO_GL', 'osmesa')

import pytest  # pylint: disable=g-import-not-at-top

from dmgait import suite  # pylint: disable=g-import-not-at-top
from tests import test_run_ppo  # pylint: disable=g-import-not-at-top

# Small banks keep the suite fast; the full-size banks are exercised by the
# benchmark and grasp_report commands.
BANK_SIZE = 12


@pytest.fixture(autouse=True, scope='session')
def grasp_cache(tmp_path_factory):
  """One cache for the test processes of a run: each bank is built once, by one of them."""
  root = tmp_path_factory.getbasetemp()
  if os.environ.get('PYTEST_XDIST_WORKER'):
    root = root.parent  # pytest-xdist's workers' temp dirs share this one.
  path = root / 'grasp_cache'
  path.mkdir(exist_ok=True)
  old = os.environ.get('DMGAIT_CACHE')
  os.environ['DMGAIT_CACHE'] = str(path)
  yield path
  if old is None:
    del os.environ['DMGAIT_CACHE']
  else:
    os.environ['DMGAIT_CACHE'] = old


@pytest.fixture
def make_env():
  """Loads hand tasks with small banks and closes them afterwards."""
  envs = []

  def make(task_name='gait_sphere_z', **task_kwargs):
    task_kwargs.setdefault('random', 0)
    if task_kwargs.get('init', 'sgs') == 'sgs':
      task_kwargs.setdefault('bank_size', BANK_SIZE)
    env = suite.load('hand', task_name, task_kwargs=task_kwargs)
    envs.append(env)
    return env

  yield make
  for env in envs:
    env.close()


@pytest.fixture(scope='session')
def trained_run(tmp_path_factory):
  """A tiny run of gait_sphere_z, 512 steps on one worker, that tests read and do not change."""
  run_dir = tmp_path_factory.mktemp('trained') / 'run'
  result = test_run_ppo.run('run_ppo.py', '--num_steps', '512', '--num_workers', '1',
                            '--run_dir', str(run_dir), *test_run_ppo.TINY)
  assert result.returncode == 0, result.stderr[-3000:]
  return run_dir
