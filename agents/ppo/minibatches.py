"""Shuffled passes over a batch in minibatches, inside one jitted function."""

import jax
import jax.numpy as jnp


def epochs(minibatch_step, carry, batch, key, num_epochs, num_minibatches):
  """Runs `minibatch_step(carry, minibatch)` over `num_epochs` shuffled passes.

  Args:
    minibatch_step: (carry, minibatch) -> (carry, output), as for `lax.scan`.
    carry: what the steps update (parameters, optimiser state).
    batch: a pytree of arrays with the same leading size.
    key: a JAX key; one subkey shuffles each pass.
    num_epochs: passes over the batch.
    num_minibatches: minibatches per pass.

  Returns:
    (carry, outputs stacked [epochs, minibatches, ...], the next key).
  """
  key, *epoch_keys = jax.random.split(key, num_epochs + 1)

  def epoch(carry, epoch_key):
    order = jax.random.permutation(epoch_key, jax.tree.leaves(batch)[0].shape[0])
    minibatches = jax.tree.map(
        lambda x: x[order].reshape((num_minibatches, -1) + x.shape[1:]), batch)
    return jax.lax.scan(minibatch_step, carry, minibatches)

  carry, outputs = jax.lax.scan(epoch, carry, jnp.stack(epoch_keys))
  return carry, outputs, key
