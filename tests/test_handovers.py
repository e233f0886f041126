"""Recorded grasps: the states a trained policy hands over, and `init='recorded'`."""

import os

import numpy as np
import pytest

from dmgait import grasp_bank
from dmgait import suite
from dmgait.initializers import recorded_grasps
from tests import test_run_ppo


def test_a_recorded_bank_resets_other_tasks_of_the_model_into_its_states(make_env, tmp_path):
  source = make_env('gait_cube_z')
  rows = []
  for _ in range(3):  # States in motion: a few steps of a random action after a reset.
    source.reset()
    for _ in range(5):
      source.step(np.random.RandomState(0).uniform(-1, 1, 15))
    rows.append(dict(qpos=source.physics.data.qpos.copy(), qvel=source.physics.data.qvel.copy(),
                     ctrl=source.physics.data.ctrl.copy(), contacts=3))
  path = tmp_path / 'bank.npz'
  bank = {name: np.stack([row[name] for row in rows]) for name in rows[0]}
  grasp_bank.write(path, recorded_grasps.bank_key(source.physics.model.ptr),
                   dict(bank, attempts=3))
  env = make_env('gait_cube_x', init='recorded', recorded_grasps=str(path))
  for _ in range(4):
    env.reset()
    matches = [np.allclose(env.physics.data.qpos, q) and np.allclose(env.physics.data.qvel, v)
               for q, v in zip(bank['qpos'], bank['qvel'])]
    assert any(matches), 'the reset state is none of the recorded ones'
  # The same file in a model of another object is refused, saying how to record one.
  other = make_env('gait_sphere_x', init='recorded', recorded_grasps=str(path))
  with pytest.raises(ValueError, match='agents/record_handovers.py --object sphere'):
    other.reset()


def test_a_missing_bank_says_how_to_record_it(make_env, tmp_path):
  env = make_env('gait_cube_x', init='recorded', recorded_grasps=str(tmp_path / 'none.npz'))
  with pytest.raises(ValueError, match='holds no grasps recorded .* record them with'):
    env.reset()
  assert not os.path.exists(tmp_path / 'none.npz')


def test_the_recorder_keeps_held_states_of_the_shipped_gait_in_motion(tmp_path):
  out = tmp_path / 'handovers.npz'
  result = test_run_ppo.run('record_handovers.py', '--object', 'cube', '--grasps', '4',
                            '--max_seconds', '3', '--out', str(out))
  assert result.returncode == 0, result.stderr[-3000:]
  env = suite.load('hand', 'gait_cube_x', task_kwargs=dict(
      init='recorded', recorded_grasps=str(out), random=0))
  speeds = []
  for _ in range(4):
    env.reset()
    assert env.task.grasp_state.num_contacts >= 2 and not env.task.grasp_state.dropped
    speeds.append(np.linalg.norm(env.physics.data.qvel[-3:]))  # The object's angular velocity.
  assert max(speeds) > 0.05, 'the recorded states are at rest, not handed over in motion'
  env.close()
