"""The shipped policies still do what they were shipped for on today's task: a change
to the model, the observations or the loader that broke one would fail here.

Every run directory `runs/gait_<object>_<axis>[_fixed]` with an `evaluation.json` is
a shipped run. Each is evaluated as shipped, from its own initial states (SGS, or the
fixed grasp for a baseline), for one episode of a fixed seed."""

import json
import math
import os
import re

import pytest

from tests import test_run_ppo

RUNS = os.path.join(test_run_ppo.ROOT, 'runs')
SHIPPED = sorted(name for name in os.listdir(RUNS)
                 if re.fullmatch(r'gait_[a-z]+_[xyz](_fixed)?', name)
                 and os.path.isfile(os.path.join(RUNS, name, 'evaluation.json')))
# By fingertips alone, more than an in-grasp motion can turn: a full turn about
# z (gaiting), half a turn about x or y (pivoting); and the regrasps that make it.
THRESHOLDS = dict(z=(2 * math.pi, 20), x=(math.pi, 5), y=(math.pi, 5))


def test_the_shipped_runs_are_found():
  assert {'gait_sphere_z', 'gait_sphere_z_fixed'} <= set(SHIPPED)


@pytest.mark.parametrize('run_name', SHIPPED)
def test_shipped_policy_turns_its_object_by_regrasping(run_name):
  axis = re.fullmatch(r'gait_[a-z]+_([xyz]).*', run_name).group(1)
  init = 'fixed' if run_name.endswith('_fixed') else 'sgs'
  result = test_run_ppo.run('evaluate.py', '--run', os.path.join(RUNS, run_name),
                            '--init', init, '--episodes', '1', '--json')
  assert result.returncode == 0, result.stderr[-3000:]
  metrics = json.loads(result.stdout.strip().splitlines()[-1])
  radians, regrasps = THRESHOLDS[axis]
  assert metrics['drop_rate'] == 0.0
  assert metrics['rotation_fingertips_rad_median'] > radians
  # ... by stepping the fingertips round it (the scripted gait makes 45 in 30 s).
  assert metrics['regrasps_median'] >= regrasps
