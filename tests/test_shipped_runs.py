"""Every shipped run still does what its evaluation.json records, on today's task.

Each run under runs/ with an `evaluation.json` (what the docs cite: the axis
policies, the fixed-start baselines, no_qd, the ablations, the stages, the
seeds and the re-orientation pairs) is evaluated as `agents/evaluate.py` does,
on the default evaluation seed, for `EPISODES` episodes, from the initial
states its file was made from. A change to the model, the observations or the
loader that broke a policy fails here.

The tolerance is the recorded episodes' own spread: the fresh episodes' mean
radians must not fall more than three standard errors (the recorded standard
deviation, at least `MIN_SPREAD_RAD`, over the square root of `EPISODES`)
below the recorded mean, and their drops must be at least one in a thousand
likely at the recorded drop rate (at least one of its episodes).
"""

import json
import math
import pathlib

import numpy as np
import pytest

from agents.ppo import evaluation
from tests import test_run_ppo

RUNS = pathlib.Path(test_run_ppo.ROOT) / 'runs'
EPISODES = 3
SEED = 1000  # agents/evaluate.py's.
MIN_SPREAD_RAD = 0.1
# Each recorded evaluation, and the initial states it was made from (the run's own).
RECORDED = {'evaluation.json': None, 'evaluation_sgs_starts.json': 'sgs'}
EVALUATIONS = sorted(
    str(path.relative_to(RUNS)) for name in RECORDED for path in RUNS.rglob(name)
    if (path.parent / 'config.json').is_file())


def test_every_kind_of_shipped_run_is_checked():
  homes = {path.split('/')[0] for path in EVALUATIONS}
  assert {'gait_sphere_z', 'gait_cube_x', 'fixed', 'no_qd', 'ablations', 'stages', 'seeds',
          'reorient'} <= homes


def _binomial_tail(k, n, p):
  """P(X >= k) for X ~ Binomial(n, p)."""
  return sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i) for i in range(k, n + 1))


@pytest.mark.parametrize('path', EVALUATIONS)
def test_shipped_run_does_what_its_evaluation_records(path):
  recorded = json.loads((RUNS / path).read_text())
  fresh, _ = evaluation.evaluate_run(RUNS / path.rsplit('/', 1)[0], EPISODES, SEED,
                                     init=RECORDED[path.rsplit('/', 1)[1]])
  spread = max(float(np.std(recorded['episode_rotation_rad'], ddof=1)), MIN_SPREAD_RAD)
  floor = recorded['rotation_rad_mean'] - 3 * spread / math.sqrt(EPISODES)
  assert fresh['rotation_rad_mean'] >= floor, (fresh['episode_rotation_rad'], floor)
  drops = sum(fresh['episode_dropped'])
  rate = max(recorded['drop_rate'], 1 / recorded['episodes'])
  assert _binomial_tail(drops, EPISODES, rate) >= 1e-3, (drops, recorded['drop_rate'])
