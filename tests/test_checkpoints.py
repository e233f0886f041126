"""Checkpoints hold only data: what they save comes back, and a pickle is refused unread."""

import os
import pickle
import shutil

import numpy as np
import pytest

from agents.ppo import checkpoints
from agents.ppo import normalization
from tests import test_run_ppo


def test_a_state_comes_back_with_its_arrays_numbers_and_nesting(tmp_path):
  state = dict(iteration=7, env_steps=2**40, wall_time_s=1.5, pending_variables=None,
               learner=dict(state=(dict(w=np.arange(6, dtype=np.float32).reshape(2, 3)),
                                   (np.int32(3), []), np.array([1, 2], np.uint32)),
                            observation_statistics=normalization.RunningStatistics(
                                2.0, np.ones(3), np.zeros(3))))
  checkpoints.save(tmp_path, 7, state)
  back = checkpoints.load(tmp_path / 'checkpoint_0000007.npz')
  assert (back['iteration'], back['env_steps'], back['wall_time_s']) == (7, 2**40, 1.5)
  assert back['pending_variables'] is None
  params, (count, empty), key = back['learner']['state']
  np.testing.assert_array_equal(params['w'], state['learner']['state'][0]['w'])
  assert params['w'].dtype == np.float32 and key.dtype == np.uint32 and int(count) == 3
  assert empty == []
  assert normalization.RunningStatistics(*back['learner']['observation_statistics']).count == 2.0


class _Payload:
  def __reduce__(self):
    return (open, (os.environ['PAYLOAD'], 'w'))  # Loading it would create this file.


@pytest.mark.parametrize('name', ['checkpoint_0000001.pkl', 'checkpoint_0000001.npz'])
def test_a_pickle_is_refused_without_running_it(tmp_path, monkeypatch, name):
  monkeypatch.setenv('PAYLOAD', str(tmp_path / 'ran'))
  directory = tmp_path / 'run' / 'checkpoints'
  directory.mkdir(parents=True)
  (directory / name).write_bytes(pickle.dumps(dict(iteration=1, learner=_Payload())))
  with pytest.raises(checkpoints.CheckpointError, match='could run code.*convert_checkpoints'):
    if name.endswith('.npz'):
      checkpoints.load(directory / name)
    else:
      checkpoints.load_latest(directory)
  assert not (tmp_path / 'ran').exists()


def test_an_npz_with_objects_in_it_is_refused(tmp_path):
  np.savez(tmp_path / 'checkpoint_0000001.npz', __structure__=np.array([{'a': 1}], object))
  with pytest.raises(checkpoints.CheckpointError, match='corrupt'):
    checkpoints.load(tmp_path / 'checkpoint_0000001.npz')


def test_a_pickled_run_converted_once_evaluates_as_before(tmp_path, trained_run):
  run_dir = tmp_path / 'run'
  shutil.copytree(trained_run, run_dir)
  expected = test_run_ppo.run('evaluate.py', '--run', str(run_dir), '--episodes', '2', '--json')
  saved = checkpoints.list_checkpoints(run_dir / 'checkpoints')
  for path in saved:  # As a run of before.
    path.with_suffix('.pkl').write_bytes(pickle.dumps(checkpoints.load(path)))
    path.unlink()
  test_run_ppo.one_line_error(test_run_ppo.run('evaluate.py', '--run', str(run_dir)),
                              'holds pickled checkpoints', 'convert_checkpoints.py')
  result = test_run_ppo.run('convert_checkpoints.py', str(run_dir))
  assert result.returncode == 0, result.stderr[-3000:]
  assert f'{len(saved)} checkpoints converted' in result.stdout
  assert not list(run_dir.glob('checkpoints/*.pkl'))
  again = test_run_ppo.run('evaluate.py', '--run', str(run_dir), '--episodes', '2', '--json')
  assert again.returncode == 0 and again.stdout == expected.stdout
