"""PPO hyper-parameters, and the command-line flags made from them."""

import dataclasses
import re

from absl import flags


@dataclasses.dataclass(frozen=True)
class PPOConfig:
  """Every PPO hyper-parameter, with the values the shipped runs used.

  Attributes:
    unroll_length: control steps each worker collects per iteration, from a
      fresh reset (an episode cut short by the budget is bootstrapped).
    num_epochs: passes over an iteration's batch. With the default task
      settings 6 passes find the gait with 10 seeds of 10, as 10 passes do,
      clicking as early (median 2.05 M steps against 1.84 M, p = 0.79), with
      the learner under 15 % of the loop's time where 10 take about 20 %
      (docs/results.md, "Six passes"); 8 found it with 5 of 5. The runs made
      before 2026-12-24 used 10 (their config.json says so).
    num_minibatches: minibatches per pass; the batch is workers * unroll_length.
      6 passes of 8 minibatches take 48 Adam steps of 512 samples per
      4,096-step batch. With 4 of 4 (16 steps) PPO moved too little per
      sample to find the regrasp in 5 M steps; with the 64-64 networks ten
      passes of 8 found the gait as often as the 256-256 networks with ten
      passes of 32, at a sixth of the update's cost, where 2 of 64, 5 of 16
      and 8 of 8 did not, at 2 ms steps and 30 s training episodes
      (docs/lab.md, "The 10-pass update").
    policy_lag: updates by which the workers' policy trails the learner's. 0:
      the workers collect with the latest parameters, then idle while the
      learner updates. 1: they collect the next batch during the update, with
      the parameters from before it (`agents/ppo/collection.py`), so the
      learner's time no longer stops collection; each batch is one update old
      when it is learned (docs/benchmarks.md has what it gains).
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
    hidden_sizes: widths of the policy's and the value's MLP layers; 64-64
      learned the gait as often as 256-256 at about a sixth of the update's time.
    finger_shared: one policy MLP for all five fingers, each finger's actions
      from its own view of the hand in its own frame (`agents/ppo/fingers.py`):
      the z-axis tasks' symmetry under a turn of 72 degrees, built in, so that a
      move one finger learns every finger knows. z-axis tasks only;
      `agents/run_ppo.py` turns it on for them unless told otherwise.
    finger_index: with `finger_shared`, each finger's view also carries the
      finger's index, so that the fingers can take turns (move back in groups)
      from a grasp that looks alike to all of them, where the symmetric policy
      must move them alike; the symmetry is then learned, not built in.
    initial_log_std: the policy's initial log standard deviation.
    observation_clip: normalised observations are clipped to +-this.
    privileged_value: the value MLP also sees what only a simulation knows (the
      object's pose and velocities, the reward's inputs), as MuJoCo Playground's
      in-hand tasks give their critics; the policy's inputs are unchanged.
    training_episode_seconds: training episodes are cut after this much
      simulated time and bootstrapped, as the step budget cuts one; 0 keeps
      the task's own 30 s. Shorter episodes start more often from SGS grasps:
      at 5 s a 4,096-step batch holds about 40 starts instead of 7, so more of
      them start where a regrasp pays. The sphere found its gait with none of
      3 seeds at 30 s, 2 of 5 at 10 s and 5 of 5 at 5 s (docs/results.md).
      Evaluation keeps 30 s.
    continued_seconds: once `continued_from_steps` are trained, each training
      episode goes on from where the one before was cut, grasp and all, for up
      to this much simulated time of one grasp before an initial state is drawn
      again; 0 starts every episode afresh. Short episodes from SGS's grasps
      never show a policy where its own gait takes the object by 25 s (the
      cylinder's sinks about 1 mm/s onto the palm, docs/lab.md); continued ones
      do, each still an episode of `training_episode_seconds` for its return,
      its metrics and GAE. A worker's first episode of an iteration starts
      afresh, so an iteration's data still depends only on the variables and
      the seeds.
    continued_from_steps: environment steps trained before episodes are
      continued (`continued_seconds`); until then every episode starts from an
      initial state, which is what finds the gait.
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


# Options that older runs may record, with the values that left them off
# (None: any value, it only shaped another retired option); their code is at
# commit e3f6785 (docs/lab.md). Such a run still evaluates; it resumes only if
# it left them off.
RETIRED = dict(update_observation_statistics=True, value_warmup_iterations=0,
               bfloat16_matmuls=False, noise_exponent=0.0, novelty_cost=0.0,
               novelty_hidden_sizes=None, novelty_embedding_size=None)


def _field_help():
  """Each field's first sentence in PPOConfig's docstring, for its flag's help."""
  attributes = PPOConfig.__doc__.split('Attributes:')[1]
  entries = re.findall(r'^    (\w+): (.*?)(?=^    \w+: |\Z)', attributes, re.M | re.S)
  return {name: ' '.join(text.split()).split('. ')[0].rstrip('.') + '.'
          for name, text in entries}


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


# Fields added after runs were recorded without them, with the value those
# runs used: a run resumes and evaluates as it was trained.
ADDED = dict(training_episode_seconds=0.0)


def from_json(values):
  """The PPOConfig of a config.json's `ppo` entry (JSON turns tuples into lists)."""
  values = {k: v for k, v in dict(ADDED, **values).items() if k not in RETIRED}
  tuples = {f.name for f in dataclasses.fields(PPOConfig) if isinstance(f.default, tuple)}
  return PPOConfig(**{k: tuple(v) if k in tuples else v for k, v in values.items()})
