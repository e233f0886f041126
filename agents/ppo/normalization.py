"""Running mean and variance (Chan et al.'s parallel update), as a plain pytree."""

from typing import NamedTuple

import numpy as np


_VARIANCE_FLOOR = 1e-6


class RunningStatistics(NamedTuple):
  count: float
  mean: np.ndarray
  m2: np.ndarray  # Sum of squared deviations from the mean.

  @classmethod
  def zeros(cls, size):
    return cls(0.0, np.zeros(size), np.zeros(size))

  @property
  def std(self):
    """The standard deviation, floored so that a near-constant input stays small;
    1 before anything is seen, so that the first batch passes unscaled."""
    if not self.count:
      return np.ones_like(self.mean)
    return np.sqrt(self.m2 / self.count + _VARIANCE_FLOOR)

  def update(self, batch):
    """Returns the statistics of everything seen so far and `batch` (rows)."""
    batch = np.asarray(batch, np.float64).reshape(-1, self.mean.shape[0])
    count = batch.shape[0]
    if not count:
      return self
    mean = batch.mean(axis=0)
    m2 = ((batch - mean) ** 2).sum(axis=0)
    total = self.count + count
    delta = mean - self.mean
    return RunningStatistics(
        count=total,
        mean=self.mean + delta * count / total,
        m2=self.m2 + m2 + delta ** 2 * self.count * count / total)

  def head(self, size):
    """The statistics of the first `size` entries."""
    return RunningStatistics(self.count, self.mean[:size], self.m2[:size])

  def normalize(self, x, clip):
    return self.normalizer(clip)(x)

  def normalizer(self, clip):
    """`normalize` with the standard deviation taken once: for an actor's every step."""
    mean, std = self.mean, self.std

    def normalize(x):
      y = np.subtract(x, mean)
      np.divide(y, std, out=y)
      np.maximum(y, -clip, out=y)
      return np.minimum(y, clip, out=y)
    return normalize
