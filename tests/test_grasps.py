"""Stable Grasp Sampling and its bank on disk; the fixed baseline."""

import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from agents.ppo import loading
from dmgait import geometry
from dmgait import grasp_bank
from dmgait import suite
from dmgait.suite import hand

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _bank_file(directory):
  (path,) = [p for p in os.listdir(directory) if p.endswith('.npz')]
  return os.path.join(directory, path)


def test_banked_grasps_touch_with_at_least_two_fingertips(make_env, tmp_path):
  env = make_env('gait_cube_z', bank_size=30, cache_dir=str(tmp_path))
  env.reset()
  sampler = env.task.initializer
  counts = []
  for i in range(30):  # Restore each grasp and let the task's own sensors judge.
    sampler.restore(env.physics, i)
    env.task.after_step(env.physics, env.random_state)
    state = env.task.grasp_state
    assert state.num_contacts >= 2 and not state.dropped
    counts.append(state.num_contacts)
  assert len(set(counts)) >= 3, f'contact counts are not diverse: {counts}'
  np.testing.assert_array_equal(
      sampler.contact_histogram, np.bincount(counts, minlength=6))
  assert 0.1 < sampler.acceptance_rate < 1.0


def test_reset_draws_from_the_bank_without_recompiling(make_env):
  env = make_env('gait_sphere_z')
  env.reset()
  model = env.physics.model.ptr
  bank = env.task.initializer.bank
  for _ in range(5):
    env.reset()
    assert env.physics.model.ptr is model
    assert env.physics.data.time == 0.0
    matches = np.all(np.isclose(bank['qpos'], env.physics.data.qpos), axis=1)
    assert matches.any(), 'the reset state is not a banked grasp'


def _bank_files(directory):
  return sorted(p for p in os.listdir(directory) if p.endswith('.npz'))


def test_bank_is_reused_and_a_changed_model_gets_its_own(tmp_path):
  kwargs = dict(random=0, bank_size=6, cache_dir=str(tmp_path))
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  env.reset()
  path = _bank_file(tmp_path)
  key = str(np.load(path)['key'])
  stamp = os.stat(path).st_mtime_ns
  again = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  again.reset()
  assert os.stat(path).st_mtime_ns == stamp, 'an up-to-date bank was rebuilt'
  changed = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  changed.task.object.geom.friction = (0.8, 0.005, 0.0001)
  changed.reset()  # Recompiles the changed MJCF on the first reset.
  (other,) = set(_bank_files(tmp_path)) - {os.path.basename(path)}
  assert str(np.load(tmp_path / other)['key']) != key
  np.testing.assert_array_equal(
      changed.task.initializer.bank['qpos'].shape, (6, changed.physics.model.nq))
  assert os.stat(path).st_mtime_ns == stamp, 'the first model\'s bank was overwritten'
  for e in (env, again, changed):
    e.close()


def test_each_physics_setting_keeps_its_own_bank(tmp_path):
  kwargs = dict(random=0, bank_size=4, cache_dir=str(tmp_path))
  first = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  first.reset()
  (path,) = _bank_files(tmp_path)
  stamp = os.stat(tmp_path / path).st_mtime_ns
  longer = suite.load('hand', 'gait_sphere_z',
                      task_kwargs=dict(kwargs, physics=dict(timestep=0.005)))
  longer.reset()
  assert len(_bank_files(tmp_path)) == 2
  again = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  again.reset()
  assert os.stat(tmp_path / path).st_mtime_ns == stamp, 'a bank was rebuilt'
  for e in (first, longer, again):
    e.close()


def test_other_sampler_parameters_get_their_own_bank(tmp_path):
  env = suite.load('hand', 'gait_sphere_z',
                   task_kwargs=dict(random=0, bank_size=4, cache_dir=str(tmp_path)))
  env.reset()
  bigger = suite.load('hand', 'gait_sphere_z',
                      task_kwargs=dict(random=0, bank_size=7, cache_dir=str(tmp_path)))
  bigger.reset()
  sizes = sorted(len(np.load(tmp_path / p)['qpos']) for p in _bank_files(tmp_path))
  assert sizes == [4, 7]
  env.close()
  bigger.close()


@pytest.mark.parametrize('damage', ['garbage', 'truncated'])
def test_corrupt_bank_is_rebuilt_with_a_warning(tmp_path, damage):
  kwargs = dict(random=0, bank_size=5, cache_dir=str(tmp_path))
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  env.reset()
  path = _bank_file(tmp_path)
  content = open(path, 'rb').read()
  with open(path, 'wb') as f:
    f.write(b'not a bank' if damage == 'garbage' else content[:len(content) // 2])
  again = suite.load('hand', 'gait_sphere_z', task_kwargs=kwargs)
  with pytest.warns(UserWarning, match='unreadable'):
    again.reset()
  assert len(again.task.initializer.bank['qpos']) == 5
  assert len(np.load(path)['qpos']) == 5
  env.close()
  again.close()


def test_bank_writes_are_atomic(tmp_path, monkeypatch):
  path = tmp_path / 'bank.npz'
  build = lambda: dict(qpos=np.zeros((2, 3)), qvel=np.zeros((2, 3)),
                       ctrl=np.zeros((2, 1)), contacts=np.array([2, 3]), attempts=4)
  grasp_bank.load_or_build(path, 'key', build)

  def interrupted(*args, **kwargs):
    raise KeyboardInterrupt
  monkeypatch.setattr(np, 'savez', interrupted)
  with pytest.raises(KeyboardInterrupt):
    grasp_bank.load_or_build(path, 'other key', build)
  assert str(np.load(path)['key']) == 'key', 'the old bank was damaged'
  left = [name for name in os.listdir(tmp_path) if name != 'bank.lock']  # The builders' lock.
  assert left == ['bank.npz'], 'a temporary file was left behind'


def test_fixed_grasp_has_all_five_fingertips(make_env):
  env = make_env('gait_cube_z', init='fixed')
  first = env.reset()
  assert env.task.grasp_state.num_contacts == 5
  assert not env.task.grasp_state.other_hand_contact
  second = env.reset()
  np.testing.assert_array_equal(first.observation['hand/joint_positions'],
                                second.observation['hand/joint_positions'])


def _fingertip_azimuths(env, index):
  """Each banked fingertip's direction (rad about z) from the object's centre, less its finger's."""
  env.task.initializer.restore(env.physics, index)
  env.physics.forward()
  frame = env.physics.bind(env.task.hand.palm_frame)
  tips = env.physics.bind(env.task.hand.fingertips).xpos
  centre = env.physics.data.xpos[env.task.object.body_id]
  local = (tips - centre) @ frame.xmat.reshape(3, 3)
  offset = np.arctan2(local[:, 1], local[:, 0]) - env.task.hand.finger_azimuths
  return np.angle(np.exp(1j * offset))


@pytest.mark.parametrize('sector_deg', [40, 72])
def test_fingertips_start_spread_over_their_sectors(make_env, tmp_path, sector_deg):
  env = make_env('gait_sphere_z', sector=np.deg2rad(sector_deg), bank_size=60,
                 cache_dir=str(tmp_path))
  env.reset()
  offsets = np.abs(np.degrees([_fingertip_azimuths(env, i) for i in range(60)]))
  # Settling lets a few fingertips slide around the sphere; most stay in sector.
  spread = np.percentile(offsets, 90)
  assert 0.7 * sector_deg / 2 < spread < sector_deg / 2 + 4.0


@pytest.mark.parametrize('rotation_axis, expected', [
    ((0, 0, 1), 0.1), ((0, 0, -1), -0.1), ((1, 0, 0), 0.0),
    ((1, 0, 1), 0.1 / np.sqrt(2))])
def test_the_turn_about_the_task_axis_of_a_known_rotation(rotation_axis, expected):
  start = np.array([np.cos(0.3), 0.0, np.sin(0.3), 0.0])  # Any orientation.
  step = np.r_[np.cos(0.05), np.sin(0.05) * np.array(rotation_axis) / np.linalg.norm(rotation_axis)]
  after = np.zeros(4)
  mujoco.mju_mulQuat(after, step, start)  # 0.1 rad about rotation_axis, in the axis' frame.
  assert geometry.turn_about(np.array([0.0, 0.0, 1.0]), start, after) == pytest.approx(
      expected, abs=1e-9)


def test_processes_that_need_the_same_missing_bank_build_it_once(tmp_path):
  script = ('from dmgait import suite\n'
            'env = suite.load("hand", "gait_cube_z", task_kwargs=dict(bank_size=150))\n'
            'env.reset()\n'
            'print(env.task.initializer.bank["qpos"].sum())\n')
  env = dict(os.environ, DMGAIT_CACHE=str(tmp_path), MUJOCO_GL='osmesa')
  processes = [subprocess.Popen([sys.executable, '-c', script], env=env, text=True,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
               for _ in range(2)]
  results = [p.communicate(timeout=300) for p in processes]
  assert all(p.returncode == 0 for p in processes), [err[-2000:] for _, err in results]
  assert sum('Sampling stable grasps' in err for _, err in results) == 1  # The other waited.
  assert results[0][0] == results[1][0]  # And read the same bank.


def _shipped_bank(task_name, task_kwargs, cache):
  """The name of the bank `task_name` resets to, and whether it came without a build."""
  env = suite.load('hand', task_name, task_kwargs=dict(task_kwargs, cache_dir=str(cache)))
  env.reset()
  sampler = env.task.initializer
  name = os.path.basename(sampler.bank_path(sampler.bank_key))
  env.close()
  return name, not os.listdir(cache)


@pytest.mark.parametrize('task_name', hand.PAPER_TASKS)
def test_every_task_starts_from_its_shipped_bank_by_default_and_in_training_at_any_orientation(task_name, tmp_path):
  for options in ({}, loading.training_task_kwargs({}),
                  loading.training_task_kwargs(dict(hand_orientation='random'))):
    name, shipped = _shipped_bank(task_name, options, tmp_path)
    assert shipped, f'{task_name} {options}: {name} was built; run agents/export_grasp_banks.py'
    assert (grasp_bank.shipped_dir() / name).is_file()


def test_the_export_command_writes_exactly_the_shipped_banks(tmp_path):
  out = tmp_path / 'grasps'
  out.mkdir()
  (out / 'stale.npz').write_bytes(b'a bank of before')
  result = subprocess.run([sys.executable, 'agents/export_grasp_banks.py', '--out', str(out)],
                          cwd=ROOT, capture_output=True, text=True,
                          env=dict(os.environ, DMGAIT_CACHE=str(tmp_path / 'cache')))
  assert result.returncode == 0, result.stderr[-3000:]
  shipped = sorted(p.name for p in grasp_bank.shipped_dir().glob('*.npz'))
  assert sorted(p.name for p in out.glob('*.npz')) == shipped
  assert f'{len(shipped)} banks in {out}' in result.stdout
  for name in shipped:  # Read from the package, written again bit for bit.
    assert (out / name).read_bytes() == (grasp_bank.shipped_dir() / name).read_bytes(), name


@pytest.mark.parametrize('task_name, options', [
    ('gait_cube_z', {}), ('gait_sphere_x', loading.training_task_kwargs({}))])
def test_a_shipped_bank_is_what_sampling_builds(task_name, options, tmp_path):
  name, _ = _shipped_bank(task_name, options, tmp_path)
  shipped = np.load(grasp_bank.shipped_dir() / name)
  env = suite.load('hand', task_name,
                   task_kwargs=dict(options, bank_size=15, cache_dir=str(tmp_path)))
  env.reset()  # Built here: another bank_size is another key.
  built = env.task.initializer.bank
  for array in ('qpos', 'qvel', 'ctrl', 'contacts'):
    np.testing.assert_array_equal(built[array], shipped[array][:15])
  env.close()
