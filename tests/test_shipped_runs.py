"""The shipped policies still finger-gait on today's task: a change to the model,
the observations or the loader that broke them would fail here."""

import json
import math
import os

import pytest

from tests import test_run_ppo

RUNS = os.path.join(test_run_ppo.ROOT, 'runs')


@pytest.mark.parametrize('run_name', ['gait_sphere_z', 'gait_sphere_z_fixed'])
def test_shipped_policy_turns_the_sphere_a_full_turn_by_regrasping(run_name):
  result = test_run_ppo.run('evaluate.py', '--run', os.path.join(RUNS, run_name),
                            '--init', 'fixed', '--episodes', '1', '--json')
  assert result.returncode == 0, result.stderr[-3000:]
  metrics = json.loads(result.stdout.strip().splitlines()[-1])
  assert metrics['drop_rate'] == 0.0
  # More than a full turn by fingertips alone, which no in-grasp motion can do...
  assert metrics['rotation_fingertips_rad_median'] > 2 * math.pi
  # ... by stepping the fingertips round it (the scripted gait makes 45 in 30 s).
  assert metrics['regrasps_median'] >= 20
