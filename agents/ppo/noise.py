"""Temporally correlated action noise for PPO's exploration.

White noise, drawn anew each step, cancels itself out: at the task's set-point
steps a joint wanders sqrt(n) steps' worth in n steps, a few hundredths of a
radian in a second, while a regrasp is a coherent move of tenths of a radian.
Noise whose power spectrum falls as 1/f^beta keeps a direction for longer
with the same per-step variance (Hollenstein, Martius and Piater, "Colored
Noise in PPO", 2023, arXiv 2312.11091: beta 0.5 works best on average for
PPO, more strongly correlated noise with more data per update). Each sample
is still a standard normal, so the policy's Gaussian log-probabilities, and
PPO's ratios, are computed as before.
"""

import numpy as np


def colored_noise(exponent, size, length, rng):
  """Noise with a 1/f^exponent power spectrum, unit variance per sample.

  Args:
    exponent: beta; 0 is white noise, 1 pink, 2 a random walk.
    size: independent sequences (one per action dimension).
    length: samples per sequence.
    rng: a `numpy.random.RandomState`.

  Returns:
    An array of shape (size, length) whose every entry is marginally N(0, 1).
  """
  if exponent < 0:
    raise ValueError(f'noise exponent must be >= 0, got {exponent}')
  if length < 2:
    raise ValueError(f'noise length must be at least 2 samples, got {length}')
  frequencies = np.fft.rfftfreq(length)
  frequencies[0] = frequencies[1]  # The lowest resolvable frequency stands in for DC.
  scale = frequencies ** (-exponent / 2.0)
  real = rng.standard_normal((size, len(scale))) * scale
  imaginary = rng.standard_normal((size, len(scale))) * scale
  # DC (and Nyquist, for an even length) are real; their variance doubles so
  # that every frequency contributes as much as its pair of real components.
  ends = [0, -1] if length % 2 == 0 else [0]
  imaginary[:, ends] = 0.0
  real[:, ends] *= np.sqrt(2.0)
  # Each of the interior frequencies contributes 4 s^2 / length^2 to the
  # variance of a sample, each real end 2 s^2 / length^2.
  weights = np.full(len(scale), 4.0)
  weights[ends] = 2.0
  std = np.sqrt(np.sum(weights * scale ** 2)) / length
  return np.fft.irfft(real + 1j * imaginary, n=length, axis=-1) / std
