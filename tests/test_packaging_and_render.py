"""The wheel carries the MJCF, the policies and the grasp banks; the render command writes a video (OSMesa)."""

import json
import os
import re
import subprocess
import sys
import textwrap
import zipfile

import imageio
import pytest

from dmgait import grasp_bank

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope='module')
def wheel(tmp_path_factory):
  out = tmp_path_factory.mktemp('wheel')
  subprocess.run(
      [sys.executable, '-m', 'pip', 'wheel', '--no-deps', '--no-build-isolation',
       '-q', '-w', str(out), ROOT], check=True)
  (name,) = [n for n in os.listdir(out) if n.endswith('.whl')]
  return out / name


def test_wheel_holds_the_mjcf_the_policies_and_the_grasp_banks(wheel):
  names = set(zipfile.ZipFile(wheel).namelist())
  expected = {'dmgait/xml/hand.xml', 'dmgait/xml/arena.xml', 'dmgait/xml/objects/common.xml'}
  expected |= {f'dmgait/xml/objects/{shape}.xml' for shape in
               ('sphere', 'cylinder', 'cube', 'icosahedron', 'dodecahedron')}
  expected |= {'dmgait/policies/shipped/index.json', 'dmgait/policies/shipped/gait_cube_z.npz'}
  expected |= {f'dmgait/grasps/{p.name}' for p in grasp_bank.shipped_dir().glob('*.npz')}
  assert len(expected) > 30 and expected <= names


def test_a_pip_user_runs_the_readmes_shipped_policy_in_a_clean_environment(wheel, tmp_path):
  """The wheel and its dependencies in a new virtual environment: every object's MJCF from
  the installed package, and the README's policy without JAX, Ray or agents/."""
  venv = tmp_path / 'venv'
  subprocess.run([sys.executable, '-m', 'venv', str(venv)], check=True)
  python = str(venv / 'bin' / 'python')
  subprocess.run([python, '-m', 'pip', 'install', '-q', '--no-compile', '-c',
                  os.path.join(ROOT, 'constraints.txt'),
                  str(wheel)], check=True, capture_output=True)
  readme = open(os.path.join(ROOT, 'README.md')).read()
  (block,) = [b for b in re.findall(r'```python\n(.*?)```', readme, re.S) if 'policies' in b]
  script = block + textwrap.dedent("""
      import importlib.util, json, sys
      assert importlib.util.find_spec('jax') is None  # Not installed: the wheel's own dependencies.
      used = {m.split('.')[0] for m in sys.modules} & {'agents', 'haiku', 'ray', 'acme'}
      assert not used, used
      import dmgait.assets
      assert dmgait.assets.XML_DIR.is_relative_to(sys.prefix), dmgait.assets.XML_DIR
      for shape in ('sphere', 'cylinder', 'cube', 'icosahedron', 'dodecahedron'):
        suite.load('hand', f'gait_{shape}_x', task_kwargs={'init': 'fixed'}).reset()
      from dmgait import metrics
      env = metrics.PhysicalMetrics(suite.load(
          'hand', policy.task, task_kwargs=dict(policy.task_kwargs, random=0)))
      timestep = env.reset()
      while not timestep.last(): timestep = env.step(policy(timestep.observation))
      print(json.dumps(dict(rotation_rad=env.summary()['rotation_rad'],
                            available=policies.available())))
      """)
  cache = tmp_path / 'cache'  # Empty: the grasps come from the wheel.
  result = subprocess.run([python, '-c', script], cwd=tmp_path, capture_output=True, text=True,
                          env=dict(os.environ, MUJOCO_GL='osmesa', DMGAIT_CACHE=str(cache)))
  assert result.returncode == 0, result.stderr[-3000:]
  assert 'Sampling stable grasps' not in result.stderr and not cache.exists()
  summary = json.loads(result.stdout.strip().splitlines()[-1])
  assert len(summary['available']) == 20
  assert summary['rotation_rad'] > 5.0  # The cube's gait: about 29 rad in 30 s.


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
