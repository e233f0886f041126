"""PPO hyper-parameters."""

import dataclasses


@dataclasses.dataclass(frozen=True)
class PPOConfig:
  """Every PPO hyper-parameter, with the values the shipped runs used.

  Attributes:
    unroll_length: control steps each worker collects per iteration, from a
      fresh reset (an episode cut short by the budget is bootstrapped).
    num_epochs: passes over an iteration's batch.
    num_minibatches: minibatches per pass; the batch is workers * unroll_length.
    learning_rate: Adam's step size.
    max_grad_norm: global gradient norm clipping.
    discount: gamma.
    gae_lambda: lambda of generalised advantage estimation.
    clip_epsilon: PPO's ratio clip.
    entropy_cost: weight of the policy entropy bonus.
    value_cost: weight of the value loss.
    normalize_advantages: standardise advantages per minibatch.
    normalize_values: learn the value of returns standardised by running
      statistics (the value head's output is de-normalised for GAE).
    hidden_sizes: widths of the policy's and the value's MLP layers.
    initial_log_std: the policy's initial log standard deviation.
    observation_clip: normalised observations are clipped to +-this.
    privileged_value: the value MLP also sees what only a simulation knows (the
      object's pose and velocities, the reward's inputs), as MuJoCo Playground's
      in-hand tasks give their critics; the policy's inputs are unchanged.
    update_observation_statistics: whether PPO's batches keep updating the
      observation normaliser; an imitated policy keeps the statistics of its
      demonstrations, which a drifting normaliser would change under it.
    value_warmup_iterations: the first iterations train the value alone, so
      that a policy that starts good (imitation, `agents/ppo/cloning.py`) is
      not pushed by the advantages of an untrained value.
  """
  unroll_length: int = 2048
  num_epochs: int = 4
  num_minibatches: int = 4
  learning_rate: float = 3e-4
  max_grad_norm: float = 0.5
  discount: float = 0.99
  gae_lambda: float = 0.95
  clip_epsilon: float = 0.2
  entropy_cost: float = 0.0
  value_cost: float = 0.5
  normalize_advantages: bool = True
  normalize_values: bool = False
  hidden_sizes: tuple = (256, 256)
  initial_log_std: float = -1.0
  observation_clip: float = 10.0
  privileged_value: bool = False
  update_observation_statistics: bool = True
  value_warmup_iterations: int = 0
