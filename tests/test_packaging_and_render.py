"""The wheel carries the MJCF; the render command writes a video (OSMesa)."""

import os
import subprocess
import sys
import zipfile

import imageio
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope='module')
def wheel(tmp_path_factory):
  out = tmp_path_factory.mktemp('wheel')
  subprocess.run(
      [sys.executable, '-m', 'pip', 'wheel', '--no-deps', '--no-build-isolation',
       '-q', '-w', str(out), ROOT], check=True)
  (name,) = [n for n in os.listdir(out) if n.endswith('.whl')]
  return out / name


def test_wheel_holds_the_mjcf(wheel):
  names = set(zipfile.ZipFile(wheel).namelist())
  expected = {'dmgait/xml/hand.xml', 'dmgait/xml/arena.xml', 'dmgait/xml/objects/common.xml'}
  expected |= {f'dmgait/xml/objects/{shape}.xml' for shape in
               ('sphere', 'cylinder', 'cube', 'icosahedron', 'dodecahedron')}
  assert expected <= names


def test_installed_wheel_loads_every_object_outside_the_checkout(wheel, tmp_path):
  target = tmp_path / 'site'
  subprocess.run([sys.executable, '-m', 'pip', 'install', '--no-deps', '-q',
                  '--target', str(target), str(wheel)], check=True)
  script = (
      'import dmgait, dmgait.assets as a\n'
      'from dmgait import suite\n'
      'assert a.XML_DIR.is_relative_to(dmgait.__path__[0]), a.XML_DIR\n'
      'for shape in ("sphere", "cylinder", "cube", "icosahedron", "dodecahedron"):\n'
      '  env = suite.load("hand", f"gait_{shape}_x", task_kwargs={"init": "fixed"})\n'
      '  env.reset(); env.close()\n'
      'print(a.XML_DIR)\n')
  env = dict(os.environ, PYTHONPATH=str(target))
  result = subprocess.run([sys.executable, '-c', script], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
  assert result.returncode == 0, result.stderr
  assert str(target) in result.stdout


def test_render_command_writes_a_video(tmp_path):
  out = tmp_path / 'cube.mp4'
  env = dict(os.environ, MUJOCO_GL='osmesa')
  result = subprocess.run(
      [sys.executable, '-m', 'dmgait.render', 'gait_cube_z', '--out', str(out),
       '--seconds', '0.5', '--init', 'fixed', '--actions', 'random',
       '--size', '96,128'],
      env=env, capture_output=True, text=True)
  assert result.returncode == 0, result.stderr
  frames = imageio.v3.imread(out)
  assert frames.shape == (10, 96, 128, 3)
  assert frames.std() > 5, 'the frames are blank'
  assert 'Traceback' not in result.stderr


def test_render_command_rejects_an_unknown_task(tmp_path):
  result = subprocess.run(
      [sys.executable, '-m', 'dmgait.render', 'gait_cup_z', '--out',
       str(tmp_path / 'x.mp4')], capture_output=True, text=True)
  assert result.returncode != 0
  assert "Unknown task 'gait_cup_z'" in result.stderr
  assert 'Traceback' not in result.stderr


def test_render_command_needs_the_fixed_grasp_for_the_scripted_gait(tmp_path):
  result = subprocess.run(
      [sys.executable, '-m', 'dmgait.render', 'gait_sphere_z', '--actions', 'scripted',
       '--out', str(tmp_path / 'x.mp4')], capture_output=True, text=True)
  assert result.returncode != 0
  assert '--init fixed' in result.stderr
  assert 'Traceback' not in result.stderr
