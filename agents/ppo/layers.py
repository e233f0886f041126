"""Haiku's MLP with a cheaper ELU.

The learner's time is mostly the policy and value MLPs' matmuls and ELUs.
`elu` is jax.nn.elu made cheaper for XLA's CPU loops; `MLP` is hk.nets.MLP
with it, with the same parameters and names.
"""

import haiku as hk
import jax
import jax.numpy as jnp


@jax.custom_jvp
def elu(x):
  """jax.nn.elu, through exp rather than expm1, its derivative from its output.

  XLA's CPU loops compute expm1 several times slower than exp, and autodiff
  of jax.nn.elu evaluates it again for the derivative; the two agree to float32
  rounding (`tests/test_layers.py`).
  """
  return jnp.where(x > 0, x, jnp.exp(jnp.minimum(x, 0.0)) - 1.0)


@elu.defjvp
def _elu_jvp(primals, tangents):
  (x,), (t,) = primals, tangents
  y = elu(x)
  return y, t * jnp.where(x > 0, 1.0, y + 1.0)


class MLP(hk.Module):
  """hk.nets.MLP with ELUs (same parameter names), its activation `elu`."""

  def __init__(self, output_sizes, activate_final=False, name=None):
    super().__init__(name=name)
    self._layers = [hk.Linear(size, name=f'linear_{index}')
                    for index, size in enumerate(output_sizes)]
    self._activate_final = activate_final

  def __call__(self, inputs):
    out = inputs
    for index, layer in enumerate(self._layers):
      out = layer(out)
      if self._activate_final or index < len(self._layers) - 1:
        out = elu(out)
    return out
