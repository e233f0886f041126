"""agents/evaluate.py with SGS's tilt range patched: TILT_MIN, TILT_MAX (rad)."""
import os, sys
sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import cli  # noqa
import numpy as np
from dmgait import geometry, grasp
from dmgait.initializers import stable_grasp_sampler as sgs
lo, hi = float(os.environ.get('TILT_MIN', 0)), float(os.environ.get('TILT_MAX', 0.15))
orig_init = sgs.StableGraspSampler.__init__
def __init__(self, *a, **k):
  k['max_tilt'] = hi; k.setdefault('bank_size', 300); k['seed'] = 77
  orig_init(self, *a, **k)
  self._sampler['tilt_min'] = lo
sgs.StableGraspSampler.__init__ = __init__
orig_pose = sgs.StableGraspSampler.sample_pose
def sample_pose(self, physics, rng):
  s = self._sampler
  position = np.array(grasp.GRASP_CENTRE) + rng.normal(0.0, s['position_noise'], 3)
  turn = geometry.axis_angle_quat(self._axis, rng.uniform(0.0, 2 * np.pi))
  tilt_axis = np.cross(self._axis, rng.normal(size=3))
  tilt = geometry.axis_angle_quat(tilt_axis / np.linalg.norm(tilt_axis), rng.uniform(s['tilt_min'], s['max_tilt']))
  quaternion = geometry.mul_quat(tilt, turn)
  count = len(self._hand.fingertips)
  azimuth = self._hand.finger_azimuths + rng.uniform(-0.5, 0.5, count) * s['sector']
  height = rng.uniform(-1.0, 1.0, count) * s['height_spread']
  outward = geometry.directions(azimuth, height)
  reach = rng.uniform(*s['annulus'], count) * self.touching_distances(physics, position, quaternion, outward)
  return position, quaternion, position + reach[:, None] * outward
sgs.StableGraspSampler.sample_pose = sample_pose
from agents import evaluate
from absl import app
app.run(evaluate.main)
