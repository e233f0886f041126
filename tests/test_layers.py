"""The MLP layers: haiku's MLP in float32, and the bfloat16 matmul's gradients."""

import haiku as hk
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from agents.ppo import layers


def _apply(module, x, seed=0):
  transformed = hk.without_apply_rng(hk.transform(lambda x: module()(x)))
  params = transformed.init(jax.random.PRNGKey(seed), x)
  return params, transformed.apply(params, x)


def test_float32_mlp_is_haikus_mlp():
  # Same names, initial values and outputs (to float32 rounding, from the ELU's
  # exp): checkpoints of runs made with hk.nets.MLP load and act the same.
  x = np.random.RandomState(0).normal(size=(4, 7)).astype(np.float32)
  ours, out = _apply(lambda: layers.MLP((16, 16, 3), name='torso'), x)
  theirs, expected = _apply(
      lambda: hk.nets.MLP([16, 16, 3], activation=jax.nn.elu, name='torso'), x)
  assert jax.tree.structure(ours) == jax.tree.structure(theirs)
  jax.tree.map(np.testing.assert_array_equal, ours, theirs)
  np.testing.assert_allclose(out, expected, rtol=1e-5, atol=1e-6)


def test_elu_and_its_derivative_are_jaxs():
  # Both sides of zero, tiny and large inputs, and zero itself (both take the derivative 1 there).
  x = jnp.asarray(np.concatenate([np.linspace(-20, 20, 4001), [-1e-7, 0.0, 1e-7]]), jnp.float32)
  np.testing.assert_allclose(layers.elu(x), jax.nn.elu(x), rtol=1e-6, atol=1e-7)
  ours = jax.vmap(jax.grad(layers.elu))(x)
  np.testing.assert_allclose(ours, jax.vmap(jax.grad(jax.nn.elu))(x), rtol=1e-6, atol=1e-7)
  # Second order too (a learner may differentiate through a gradient).
  np.testing.assert_allclose(jax.vmap(jax.grad(jax.grad(layers.elu)))(x),
                             jax.vmap(jax.grad(jax.grad(jax.nn.elu)))(x), rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize('x_shape', [(64, 95), (16, 5, 95)])
def test_bfloat16_matmul_gradients_match_float32(x_shape):
  rng = np.random.RandomState(1)
  x = jnp.asarray(rng.normal(size=x_shape), jnp.float32)
  w = jnp.asarray(rng.normal(size=(95, 48)) / 10, jnp.float32)
  target = jnp.asarray(rng.normal(size=x_shape[:-1] + (48,)), jnp.float32)

  def loss(matmul):
    return lambda x, w: jnp.sum(jnp.tanh(matmul(x, w)) * target)

  value16, grads16 = jax.value_and_grad(loss(layers.bfloat16_matmul), (0, 1))(x, w)
  value32, grads32 = jax.value_and_grad(loss(jnp.matmul), (0, 1))(x, w)
  assert float(value16) == pytest.approx(float(value32), rel=2e-2)
  for g16, g32 in zip(grads16, grads32):
    assert g16.shape == g32.shape and g16.dtype == jnp.float32
    # bfloat16 keeps 8 bits of mantissa: errors of a few tenths of a per cent.
    assert float(jnp.linalg.norm(g16 - g32) / jnp.linalg.norm(g32)) < 2e-2


def test_bfloat16_mlp_rounds_only_the_matmuls():
  x = np.random.RandomState(2).normal(size=(32, 95)).astype(np.float32)
  params32, out32 = _apply(lambda: layers.MLP((64, 64, 4), name='value'), x)
  params16, out16 = _apply(lambda: layers.MLP((64, 64, 4), bfloat16=True, name='value'), x)
  jax.tree.map(np.testing.assert_array_equal, params16, params32)  # float32 weights.
  assert out16.dtype == jnp.float32
  error = float(jnp.linalg.norm(out16 - out32) / jnp.linalg.norm(out32))
  assert 0 < error < 2e-2
