"""Results over seeds as the field reports them: Agarwal et al. (2021), rliable's method.

The interquartile mean (IQM: the mean of the middle half of the runs) with a
95 % interval from a stratified bootstrap (each task's seeds resampled within
the task), and performance profiles (the share of runs scoring above each
threshold, with its interval).
"""

import numpy as np

_REPS = 2000


def iqm(scores):
  """The mean of the middle half of `scores` (rliable's `aggregate_iqm` of one list).

  The quartiles are cut by weight, as scipy's `trim_mean(scores, 0.25)` of a
  multiple of four is, so that a run straddling a quartile counts in part.
  """
  values = np.sort(np.asarray(scores, float).ravel())
  n = len(values)
  if not n:
    raise ValueError('no scores')
  low, high = n / 4, 3 * n / 4
  edges = np.arange(n)
  weights = np.clip(np.minimum(edges + 1, high) - np.maximum(edges, low), 0, 1)
  return float(weights @ values / weights.sum())


def stratified_bootstrap(runs, statistic, seed=0, reps=_REPS):
  """(point, low, high): `statistic` of the pooled runs and its 95 % percentile interval.

  `runs` is {task: [score of each seed]}; each replicate resamples every task's
  seeds with replacement, keeping the task's count, and pools them.
  `statistic` maps the pooled scores to a number or an array.
  """
  rng = np.random.default_rng(seed)
  tasks = [np.asarray(scores, float) for scores in runs.values()]
  point = np.asarray(statistic(np.concatenate(tasks)))
  replicates = [statistic(np.concatenate([t[rng.integers(0, len(t), len(t))] for t in tasks]))
                for _ in range(reps)]
  low, high = np.percentile(replicates, [2.5, 97.5], axis=0)
  return point, low, high


def performance_profile(runs, thresholds, seed=0, reps=_REPS):
  """The share of runs scoring above each of `thresholds`, and its interval: (point, low, high)."""
  thresholds = np.asarray(thresholds, float)
  return stratified_bootstrap(
      runs, lambda scores: (scores[:, None] > thresholds[None, :]).mean(axis=0), seed, reps)
