"""rliable's statistics of seeds, and the seeds figure on the shipped sphere seeds."""

import json
import os

import numpy as np
import pytest
from scipy import stats

from agents import seed_statistics
from tests import test_figures


def test_the_iqm_is_the_mean_of_the_middle_half():
  assert seed_statistics.iqm([8, 1, 7, 2, 6, 3, 5, 4]) == pytest.approx(4.5)  # Of 3, 4, 5, 6.
  rng = np.random.default_rng(0)
  for n in (4, 12, 40):
    scores = rng.exponential(size=n)
    assert seed_statistics.iqm(scores) == pytest.approx(stats.trim_mean(scores, 0.25))
  assert seed_statistics.iqm([1, 2, 3]) == pytest.approx(2.0)  # A quarter of 1 and of 3.
  assert seed_statistics.iqm([0, 0, 0, 100]) == pytest.approx(0.0)  # An outlier is cut.
  with pytest.raises(ValueError):
    seed_statistics.iqm([])


def test_the_stratified_bootstrap_resamples_within_each_task():
  # A task of one seed is that seed in every replicate; a constant task, its constant.
  point, low, high = seed_statistics.stratified_bootstrap({'a': [2.0], 'b': [5.0] * 4}, np.mean)
  assert point == low == high == pytest.approx((2 + 4 * 5) / 5)
  rng = np.random.default_rng(1)
  runs = {'a': rng.normal(0, 1, 10), 'b': rng.normal(10, 1, 10)}
  point, low, high = seed_statistics.stratified_bootstrap(runs, seed_statistics.iqm)
  assert low < point < high and high - low < 4
  assert seed_statistics.stratified_bootstrap(runs, seed_statistics.iqm)[1] == low  # Seeded.


def test_the_performance_profile_is_the_share_above_each_threshold():
  share, low, high = seed_statistics.performance_profile({'a': [1, 2, 3, 4]}, [0, 1.5, 3.5, 5])
  np.testing.assert_allclose(share, [1, 0.75, 0.25, 0])
  assert np.all(low <= share) and np.all(share <= high)
  np.testing.assert_allclose([low[0], high[0], low[-1], high[-1]], [1, 1, 0, 0])


def test_the_seeds_figure_reports_each_seed_of_the_sphere(tmp_path):
  result = test_figures._figures('seeds', '--out', str(tmp_path))
  assert result.returncode == 0, result.stderr[-2000:]
  numbers = json.loads((tmp_path / 'seeds.json').read_text())
  sphere = numbers['tasks']['gait_sphere_z']
  assert sphere['seeds'] == list(range(10))  # runs/gait_sphere_z is seed 0 of the recipe.
  for seed in range(10):
    run = (os.path.join(test_figures.ROOT, 'runs', 'gait_sphere_z') if seed == 0 else
           os.path.join(test_figures.ROOT, 'runs', 'seeds', 'gait_sphere_z', f'seed_{seed}'))
    evaluation = json.load(open(os.path.join(run, 'evaluation.json')))
    assert sphere['rotation_rad'][str(seed)] == evaluation['rotation_rad_median']
  clicks = list(sphere['steps_to_click_m'].values())
  assert sphere['clicked'] == 10 and min(clicks) <= sphere['click_iqm_m'][0] <= max(clicks)
  iqm, low, high = sphere['rotation_iqm_rad']
  assert low <= iqm <= high and iqm == pytest.approx(
      seed_statistics.iqm(list(sphere['rotation_rad'].values())))
  assert '| `gait_sphere_z` | 10 | 10 |' in result.stdout
  assert (tmp_path / 'seeds.png').stat().st_size > 10000


def test_the_seeds_figure_without_seeds_is_a_one_line_error(tmp_path):
  result = test_figures._figures('seeds', '--runs', str(tmp_path), '--out', str(tmp_path))
  assert result.returncode == 2 and 'no seeds in' in result.stderr
  assert 'Traceback' not in result.stderr
