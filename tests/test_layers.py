"""The MLP layers: haiku's MLP, with the cheaper ELU."""

import haiku as hk
import jax
import jax.numpy as jnp
import numpy as np

from agents.ppo import layers


def _apply(module, x, seed=0):
  transformed = hk.without_apply_rng(hk.transform(lambda x: module()(x)))
  params = transformed.init(jax.random.PRNGKey(seed), x)
  return params, transformed.apply(params, x)


def test_the_mlp_is_haikus_mlp():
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
