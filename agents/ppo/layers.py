"""Haiku's MLP with a cheaper ELU, and the option of bfloat16 matmuls for AMX.

The learner's time is mostly the policy and value MLPs' matmuls and ELUs.
`elu` is jax.nn.elu made cheaper for XLA's CPU loops. On CPUs with AMX, XLA
runs bfloat16 matmuls at about 3 times the float32 rate, but only on operands
laid out row-major: with the transposed operands of the backward pass they ran
slower than float32. `bfloat16_matmul` gives the backward pass row-major
copies. Weights, biases, activations and the optimiser stay float32; only the
matmuls' operands are rounded, as TPUs do with float32 matmuls by default. A
CPU without bfloat16 instructions gains nothing.
"""

import haiku as hk
import jax
import jax.numpy as jnp
import numpy as np


def _row_major_transpose(a):
  # A bare transpose would be folded into the dot as a strided operand; the
  # barrier keeps the transposed copy in memory.
  return jax.lax.optimization_barrier(a.T.reshape(-1)).reshape(a.shape[::-1])


def _dot(a, b):
  return jnp.dot(a, b, preferred_element_type=jnp.float32)


@jax.custom_vjp
def bfloat16_matmul(x, w):
  """x @ w with bfloat16 operands and a float32 result; x is [..., k], w [k, n]."""
  return _dot(x.astype(jnp.bfloat16), w.astype(jnp.bfloat16))


def _forward(x, w):
  x16, w16 = x.astype(jnp.bfloat16), w.astype(jnp.bfloat16)
  return _dot(x16, w16), (x16, w16)


def _backward(saved, g):
  x16, w16 = saved
  g16 = g.astype(jnp.bfloat16)
  rows = g16.reshape(-1, g16.shape[-1])
  dx = _dot(g16, _row_major_transpose(w16))
  dw = _dot(_row_major_transpose(x16.reshape(-1, x16.shape[-1])), rows)
  return dx, dw


bfloat16_matmul.defvjp(_forward, _backward)


@jax.custom_jvp
def elu(x):
  """jax.nn.elu, through exp rather than expm1, its derivative from its output.

  XLA's CPU loops compute expm1 several times slower than exp, and autodiff
  of jax.nn.elu evaluates it again for the derivative; the two agree to float32
  rounding (`tests/test_layers.py`). With the 2-D products of `networks.py`
  this took about a third off the 64-64 update's time (docs/benchmarks.md, "A cheaper ELU and 2-D products").
  """
  return jnp.where(x > 0, x, jnp.exp(jnp.minimum(x, 0.0)) - 1.0)


@elu.defjvp
def _elu_jvp(primals, tangents):
  (x,), (t,) = primals, tangents
  y = elu(x)
  return y, t * jnp.where(x > 0, 1.0, y + 1.0)


class Linear(hk.Linear):
  """hk.Linear (same parameters and initialisation), optionally with `bfloat16_matmul`."""

  def __init__(self, output_size, bfloat16=False, name=None):
    super().__init__(output_size, name=name)
    self._bfloat16 = bfloat16

  def __call__(self, inputs):
    if not self._bfloat16:
      return super().__call__(inputs)
    input_size = inputs.shape[-1]
    w = hk.get_parameter('w', [input_size, self.output_size], inputs.dtype,
                         init=hk.initializers.TruncatedNormal(1.0 / np.sqrt(input_size)))
    b = hk.get_parameter('b', [self.output_size], inputs.dtype, init=jnp.zeros)
    return bfloat16_matmul(inputs, w) + b


class MLP(hk.Module):
  """hk.nets.MLP with ELUs (same parameter names), its layers `Linear`, its ELU `elu`."""

  def __init__(self, output_sizes, activate_final=False, bfloat16=False, name=None):
    super().__init__(name=name)
    self._layers = [Linear(size, bfloat16, name=f'linear_{index}')
                    for index, size in enumerate(output_sizes)]
    self._activate_final = activate_final

  def __call__(self, inputs):
    out = inputs
    for index, layer in enumerate(self._layers):
      out = layer(out)
      if self._activate_final or index < len(self._layers) - 1:
        out = elu(out)
    return out
