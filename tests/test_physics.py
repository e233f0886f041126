"""The physics options: the default step, options reaching the model, and touch at each step."""

import json
import os
import subprocess
import sys

import pytest

from dmgait import probes
from dmgait import suite
from dmgait import task as task_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_every_task_steps_the_default_physics(make_env):
  env = make_env('gait_cube_x')
  options = env.physics.model.opt
  assert env.physics.timestep() == task_module.PHYSICS.timestep == 0.01
  assert round(env.control_timestep() / env.physics.timestep()) == 5
  assert (options.iterations, options.ls_iterations, options.noslip_iterations) == (
      task_module.PHYSICS.iterations, task_module.PHYSICS.ls_iterations,
      task_module.PHYSICS.noslip_iterations)
  assert env.task.physics_options == task_module.PHYSICS


def test_physics_options_reach_the_model(make_env):
  env = make_env('gait_sphere_z', physics=dict(
      timestep=0.005, cone='pyramidal', noslip_iterations=3, impratio=2.0, iterations=30))
  options = env.physics.model.opt
  assert env.physics.timestep() == 0.005
  assert round(env.control_timestep() / env.physics.timestep()) == 10
  assert (options.noslip_iterations, options.impratio, options.iterations) == (3, 2.0, 30)
  assert options.cone == 0  # mjCONE_PYRAMIDAL
  assert make_env('gait_sphere_z', physics=task_module.PhysicsOptions()).physics.timestep() == 0.002


@pytest.mark.parametrize('text,message', [
    ('timestep=0.03', r'must divide the control step \(0.05 s\), got 0.03'),
    ('timestep=0', 'must divide the control step'),
    ('steps=3', r"Unknown physics options \['steps'\]; allowed: timestep, iterations"),
    ('iterations=many', 'iterations takes a number'),
    ('iterations=0', 'iterations and ls_iterations must be >= 1'),
    ('cone=round', "cone must be 'elliptic' or 'pyramidal'"),
    ('impratio=0.5', 'impratio must be >= 1'),
    ('timestep', 'key=value pairs'),
])
def test_bad_physics_says_what_is_allowed(text, message):
  with pytest.raises(ValueError, match=message):
    task_module.parse_physics(text)
  if '=' in text and 'many' not in text:
    key, value = text.split('=')
    value = value if key in ('cone', 'steps') else float(value)
    with pytest.raises(ValueError, match=message):
      suite.load('hand', 'gait_cube_z', task_kwargs=dict(physics={key: value}))


def test_parse_physics_names_only_what_it_was_given():
  assert task_module.parse_physics('timestep=0.005,cone=pyramidal,iterations=20') == dict(
      timestep=0.005, cone='pyramidal', iterations=20)
  assert task_module.parse_physics('') == {}


@pytest.mark.parametrize('timestep', [0.002, 0.005, 0.01])
@pytest.mark.parametrize('force', [0.5, 2.0])
def test_a_pressed_fingertip_reads_the_press_at_every_step(make_env, timestep, force):
  env = make_env('gait_cube_z', init='fixed', physics=dict(timestep=timestep))
  env.reset()
  probes.press(env, 1, (0.0, 0.0, 1.0), force)
  assert env.task.hand.touch.forces[1] == pytest.approx(force, rel=0.01)


def test_the_study_compares_settings_in_one_table(tmp_path):
  out = tmp_path / 'study.json'
  result = subprocess.run(
      [sys.executable, os.path.join(ROOT, 'agents', 'physics_study.py'),
       '--setting', 'timestep=0.002', '--setting', 'timestep=0.01', '--episodes', '1',
       '--grasps', '2', '--hold', '0.5', '--bank_size', '8', '--rounds', '1',
       '--speed_steps', '100', '--out', str(out)],
      capture_output=True, text=True, cwd=ROOT, env=dict(os.environ, PYTHONWARNINGS='ignore'))
  assert result.returncode == 0, result.stderr[-3000:]
  table = result.stdout.splitlines()
  assert any(line.startswith('timestep=0.01 ') for line in table)
  assert 'policy rad' in result.stdout
  study = json.loads(out.read_text())
  for name in ('timestep=0.002', 'timestep=0.01'):
    r = study['settings'][name]
    assert r['control_steps_per_s'] > 0 and r['env_over_raw'] > 0  # Timings: no bounds.
    assert 0 < r['grasps_sphere']['acceptance'] <= 1 and 0 <= r['grasps_cube']['held'] <= 1
    assert r['touch_force_ratio'] == pytest.approx([1.0] * 3, rel=0.01)
    assert r['gait_sphere']['rotation_rad'] > 6.3  # 30 s of the scripted gait.
    assert 'rotation_rad_median' in r['policy']
