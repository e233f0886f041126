"""Experiment (not kept): plans that charge each take-over its policy's start-up time.

    python agents/reorient_deadtime.py --object cube --episodes 100 --seed 3000 --sensing object --json
"""
import sys, json, itertools; sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import cli
import numpy as np
from absl import flags, app
from agents import reorient, sequencer as S
from dmgait import reorientation as R

def model(run):
  e = json.load(open(f'{run}/evaluation.json'))['rotation_rad_median_by_time']
  t = np.array([float(k) for k in e]); r = np.array(list(e.values()))
  keep = t >= 10
  slope, icpt = np.polyfit(t[keep], r[keep], 1)
  return slope, max(0.0, -icpt / slope)

START = {}
orig_plan = R.plan
def plan(rotation, rates, tolerance=0.0):
  rotation = np.asarray(rotation, float)
  exact = [R._turns(a, 'zxz') for a in R._zxz(rotation)]
  exact += [R._turns(a, 'xzx') for a in R._zxz(R._SWAP_X_Z @ rotation @ R._SWAP_X_Z.T)]
  cands = []
  for turns in exact:
    for kept in itertools.product((True, False), repeat=len(turns)):
      some = [t for t, k in zip(turns, kept) if k]
      if all(kept) or R.rotation_angle(rotation @ R.compose(some).T) <= tolerance:
        cands.append(R._merged(some))
  usable = [t for t in cands if all(a in rates for a, _ in t)]
  if not usable: return None
  acting = START.get('acting')
  cost = lambda turns: sum(ang / rates[a] + (0 if (i == 0 and a == acting) else START[a]) for i, (a, ang) in enumerate(turns))
  return min(usable, key=cost)
R.plan = plan
orig_init = S.Sequencer._plan
def _plan(self, o, t, replan=False):
  START['acting'] = self.axis
  return orig_init(self, o, t, replan)
S.Sequencer._plan = _plan
orig_load = reorient.load_runs
def load_runs(runs):
  p, rates, s = orig_load(runs)
  for a, run in runs.items():
    rates[a], START[a] = model(run)
  print('model', rates, START, file=sys.stderr)
  return p, rates, s
reorient.load_runs = load_runs
if __name__ == '__main__':
  app.run(reorient.main)
