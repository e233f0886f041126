"""The policy (a diagonal Gaussian) and the value function: two haiku MLPs."""

import dataclasses
from typing import Callable

import distrax
import haiku as hk
import jax.numpy as jnp

from agents.ppo import layers
from dmgait.policies import inputs


@dataclasses.dataclass(frozen=True)
class PPONetworks:
  init: Callable  # (rng, observation) -> params
  apply: Callable  # (params, observation) -> (distrax distribution, value)


def make_networks(action_size, hidden_sizes, initial_log_std, policy_input_size=None,
                  finger_shared=False, finger_index=False):
  """Separate policy and value MLPs; the policy's log std is state-independent.

  The policy reads the first `policy_input_size` observation entries (all when
  None); the value reads all of them, privileged ones included. With
  `finger_shared` the policy's entries are the fingers' rows and one MLP gives
  each finger's actions from its view (`dmgait/policies/inputs.py`), with one log
  std per joint of a finger; `finger_index` adds the finger's index to its view.
  """
  shared = inputs.NUM_FINGERS if finger_shared else 1

  def forward(observation):
    policy_input = observation[..., :policy_input_size]
    if finger_shared:
      rows = policy_input.reshape(policy_input.shape[:-1] + (shared, -1))
      views = inputs.views(rows, jnp, finger_index)
      # A row per sample and finger: the layers' products and their gradients
      # are then 2-D, which XLA runs without transposed copies of the batch.
      policy_input = views.reshape(-1, views.shape[-1])
    torso = layers.MLP(hidden_sizes, activate_final=True, name='policy_torso')(policy_input)
    # A near-zero initial mean: the untrained policy holds the grasp and
    # explores around it, instead of drifting every joint one way.
    mean = hk.Linear(action_size // shared, w_init=hk.initializers.VarianceScaling(1e-4),
                     name='policy_head')(torso)
    mean = mean.reshape(observation.shape[:-1] + (action_size,))
    log_std = jnp.tile(hk.get_parameter(
        'log_std', (action_size // shared,),
        init=hk.initializers.Constant(initial_log_std)), shared)
    value = layers.MLP(tuple(hidden_sizes) + (1,), name='value')(observation)
    policy = distrax.MultivariateNormalDiag(mean, jnp.exp(log_std) * jnp.ones_like(mean))
    return policy, value[..., 0]

  transformed = hk.without_apply_rng(hk.transform(forward))
  return PPONetworks(init=transformed.init, apply=transformed.apply)
