"""The policy's networks in numpy, for the actors: no JAX in a worker.

A worker acts on one observation at a time, where numpy's few small matmuls
cost less than a jitted call, and it starts faster without importing JAX.
"""

import numpy as np

from agents.ppo import fingers


def _elu(x):
  return np.where(x > 0, x, np.expm1(np.minimum(x, 0)))


def _to_bfloat16(x):
  import ml_dtypes  # pylint: disable=g-import-not-at-top  # 0.5 s at start-up, rarely used.
  return np.asarray(x).astype(ml_dtypes.bfloat16).astype(np.float64)


def _mlp(layers, x, activate_final=False, bfloat16=False):
  for i, (w, b) in enumerate(layers):
    x = (_to_bfloat16(x) if bfloat16 else x) @ w + b
    if activate_final or i < len(layers) - 1:
      x = _elu(x)
  return x


class NumpyPolicy:
  """The same networks evaluated in numpy, for acting one observation at a time.

  At batch size 1 a jitted JAX call costs about 250 us on this machine's CPUs,
  half an environment step; these few small matmuls cost a fraction of that.
  With `bfloat16` the MLPs' matmul operands are rounded as the learner's are
  (`agents/ppo/layers.py`), so that the actors sample from, and log the
  probabilities of, the very policy the learner differentiates: PPO's ratio
  then starts at 1, where the float64 policy's would be off by the rounding.
  `tests/test_ppo_learner.py` checks that both give the same outputs.
  """

  def __init__(self, params, finger_shared=False, finger_index=False, bfloat16=False):
    self._bfloat16 = bfloat16

    def layer(name, rounded=False):
      w = np.asarray(params[name]['w'], np.float64)
      return (_to_bfloat16(w) if rounded else w,
              np.asarray(params[name]['b'], np.float64))

    def layers(prefix):
      names = sorted((k for k in params if k.startswith(prefix + '/')),
                     key=lambda k: int(k.rsplit('_', 1)[1]))
      return [layer(name, bfloat16) for name in names]
    self._torso = layers('policy_torso')
    self._shared = fingers.NUM_FINGERS if finger_shared else 1
    self._index = finger_index
    # The policy's observation entries (a finger's view holds all of them).
    self.input_size = self._torso[0][0].shape[0] - (fingers.NUM_FINGERS if finger_index else 0)
    self._head = layer('policy_head')
    self._value = layers('value')
    self.std = np.tile(np.exp(np.asarray(params['~']['log_std'], np.float64)), self._shared)
    self._log_normalizer = -np.log(self.std).sum() - 0.5 * len(self.std) * np.log(2 * np.pi)

  def mean(self, observation):
    policy_input = observation[:self.input_size]
    if self._shared > 1:
      policy_input = fingers.views(policy_input.reshape(self._shared, -1),
                                   with_index=self._index)
    torso = _mlp(self._torso, policy_input, activate_final=True, bfloat16=self._bfloat16)
    return _mlp([self._head], torso).reshape(-1)

  def value(self, observation):
    return float(_mlp(self._value, observation, bfloat16=self._bfloat16)[0])

  def log_prob(self, action, mean):
    z = (action - mean) / self.std
    return float(self._log_normalizer - 0.5 * z @ z)
