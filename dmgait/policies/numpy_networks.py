"""The policy's networks in numpy: no JAX in a worker or a shipped policy.

A worker acts on one observation at a time, where numpy's few small matmuls
cost less than a jitted call, and it starts faster without importing JAX.
"""

import numpy as np

from dmgait.policies import inputs


def _elu(x):
  # expm1(min(x, 0)) is 0 where x > 0 and at least x elsewhere (e^x >= 1 + x),
  # so the max is elu: three ufuncs on the small arrays, half np.where's time.
  out = np.expm1(np.minimum(x, 0.0))
  return np.maximum(out, x, out=out)


def _mlp(layers, x, activate_final=False):
  for i, (w, b) in enumerate(layers):
    x = x @ w + b
    if activate_final or i < len(layers) - 1:
      x = _elu(x)
  return x


class NumpyPolicy:
  """The same networks evaluated in numpy, for acting one observation at a time.

  At batch size 1 a jitted JAX call costs about 250 us on this machine's CPUs,
  half an environment step; these few small matmuls cost a fraction of that.
  `tests/test_ppo_learner.py` checks that both give the same outputs.
  """

  def __init__(self, params, finger_shared=False, finger_index=False):

    def layer(name):
      return (np.asarray(params[name]['w'], np.float64),
              np.asarray(params[name]['b'], np.float64))

    def layers(prefix):
      names = sorted((k for k in params if k.startswith(prefix + '/')),
                     key=lambda k: int(k.rsplit('_', 1)[1]))
      return [layer(name) for name in names]
    self._torso = layers('policy_torso')
    self._shared = inputs.NUM_FINGERS if finger_shared else 1
    self._index = finger_index
    # The policy's observation entries (a finger's view holds all of them).
    self.input_size = self._torso[0][0].shape[0] - (inputs.NUM_FINGERS if finger_index else 0)
    self._head = layer('policy_head')
    self._value = layers('value')
    self.std = np.tile(np.exp(np.asarray(params['~']['log_std'], np.float64)), self._shared)
    self._log_normalizer = -np.log(self.std).sum() - 0.5 * len(self.std) * np.log(2 * np.pi)

  def mean(self, observation):
    policy_input = observation[:self.input_size]
    if self._shared > 1:
      policy_input = inputs.views(policy_input.reshape(self._shared, -1),
                                   with_index=self._index)
    torso = _mlp(self._torso, policy_input, activate_final=True)
    return _mlp([self._head], torso).reshape(-1)

  def value(self, observation):
    return float(_mlp(self._value, observation)[0])

  def log_prob(self, action, mean):
    z = (action - mean) / self.std
    return float(self._log_normalizer - 0.5 * z @ z)
