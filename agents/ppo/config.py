"""PPO hyper-parameters, and the command-line flags made from them."""

import dataclasses
import re

from absl import flags


@dataclasses.dataclass(frozen=True)
class PPOConfig:
  """Every PPO hyper-parameter; the defaults are the shipped recipe's.

  Attributes:
    unroll_length: control steps each worker collects per iteration, from a fresh reset.
    num_epochs: passes over an iteration's batch.
    num_minibatches: minibatches per pass; the batch is workers * unroll_length.
    policy_lag: 0 collects with the latest parameters; 1 collects the next batch during the update.
    learning_rate: Adam's step size.
    max_grad_norm: global gradient norm clipping.
    discount: gamma.
    gae_lambda: lambda of generalised advantage estimation.
    clip_epsilon: PPO's ratio clip.
    entropy_cost: weight of the policy entropy bonus.
    value_cost: weight of the value loss.
    normalize_advantages: standardise advantages per minibatch.
    normalize_values: learn the value of returns standardised by running statistics.
    hidden_sizes: widths of the policy's and the value's MLP layers.
    finger_shared: one policy MLP for all five fingers, each in its own frame (z-axis tasks).
    finger_index: with finger_shared, each finger's view also carries its index.
    initial_log_std: the policy's initial log standard deviation.
    observation_clip: normalised observations are clipped to +-this.
    privileged_value: the value MLP also sees the object's pose and velocities.
    training_episode_seconds: training episodes are cut after this long and bootstrapped; 0: 30 s.
    continued_seconds: after continued_from_steps, episodes go on from the last one's state this long.
    continued_from_steps: environment steps trained before episodes are continued.
  """
  unroll_length: int = 2048
  num_epochs: int = 6
  num_minibatches: int = 8
  policy_lag: int = 0
  learning_rate: float = 3e-4
  max_grad_norm: float = 0.5
  discount: float = 0.99
  gae_lambda: float = 0.95
  clip_epsilon: float = 0.2
  entropy_cost: float = 0.0
  value_cost: float = 0.5
  normalize_advantages: bool = True
  normalize_values: bool = False
  hidden_sizes: tuple = (64, 64)
  finger_shared: bool = False
  finger_index: bool = False
  initial_log_std: float = -1.0
  observation_clip: float = 10.0
  privileged_value: bool = False
  training_episode_seconds: float = 5.0
  continued_seconds: float = 0.0
  continued_from_steps: int = 0

  def __post_init__(self):
    if self.policy_lag not in (0, 1):
      raise ValueError(f'policy_lag must be 0 (collect, then learn) or 1 (collect the next '
                       f'batch while learning), got {self.policy_lag}')
    if min(self.unroll_length, self.num_epochs, self.num_minibatches,
           *self.hidden_sizes) < 1:
      raise ValueError('unroll_length, num_epochs, num_minibatches and hidden_sizes must be '
                       f'>= 1, got {self.unroll_length}, {self.num_epochs}, '
                       f'{self.num_minibatches}, {self.hidden_sizes}')
    if self.training_episode_seconds < 0:
      raise ValueError('training_episode_seconds must be > 0, or 0 for the task\'s own, got '
                       f'{self.training_episode_seconds}')
    if self.continued_seconds and not (
        0 < self.training_episode_seconds < self.continued_seconds):
      raise ValueError('continued_seconds must be 0, or longer than training_episode_seconds '
                       f'(> 0) whose episodes it continues, got {self.continued_seconds} and '
                       f'{self.training_episode_seconds}')
    if self.continued_from_steps < 0:
      raise ValueError(f'continued_from_steps must be >= 0, got {self.continued_from_steps}')
    if self.finger_index and not self.finger_shared:
      raise ValueError('finger_index needs the finger-shared policy (finger_shared)')

  def check_batch(self, num_workers):
    """Raises ValueError unless `num_workers` segments split into the minibatches."""
    batch_size = num_workers * self.unroll_length
    if batch_size % self.num_minibatches:
      raise ValueError(f'workers x unroll_length ({batch_size}) must divide into '
                       f'{self.num_minibatches} minibatches')


def _field_help():
  """Each field's line in PPOConfig's docstring, for its flag's help."""
  attributes = PPOConfig.__doc__.split('Attributes:')[1]
  entries = re.findall(r'^    (\w+): (.*)$', attributes, re.M)
  return {name: text.rstrip('.') + '.' for name, text in entries}


def define_flags(**defaults):
  """Defines a flag per PPOConfig field, named after it; `defaults` replace the fields'."""
  help_texts = _field_help()
  define = {bool: flags.DEFINE_bool, int: flags.DEFINE_integer,
            float: flags.DEFINE_float, tuple: flags.DEFINE_list}
  for field in dataclasses.fields(PPOConfig):
    default = defaults.get(field.name, field.default)
    if isinstance(field.default, tuple) and default is not None:
      default = [str(v) for v in default]
    define[type(field.default)](field.name, default, help_texts[field.name])


def from_flags(**values):
  """The PPOConfig of the flags `define_flags` made; `values` replace theirs.

  Raises:
    ValueError: if a tuple field's flag holds something other than integers.
  """
  kwargs = {}
  for field in dataclasses.fields(PPOConfig):
    value = flags.FLAGS[field.name].value
    if isinstance(field.default, tuple):
      try:
        value = tuple(int(v) for v in value)
      except ValueError:
        raise ValueError(f'--{field.name} must be integers separated by commas, '
                         f'got {",".join(value)}') from None
    kwargs[field.name] = value
  return PPOConfig(**dict(kwargs, **values))


def from_json(values):
  """The PPOConfig of a config.json's `ppo` entry (JSON turns tuples into lists)."""
  tuples = {f.name for f in dataclasses.fields(PPOConfig) if isinstance(f.default, tuple)}
  return PPOConfig(**{k: tuple(v) if k in tuples else v for k, v in values.items()})
