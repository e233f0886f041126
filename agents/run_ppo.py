"""Trains a finger-gaiting policy with PPO: Ray workers running Acme loops, one learner.

    python agents/run_ppo.py --task gait_sphere_z --num_steps 5000000

Writes into --run_dir: config.json, metrics.csv (one row per iteration),
learning_curve.png and checkpoints/ (atomic, the last few kept). --resume
continues a run exactly where its last checkpoint left it.
"""

import concurrent.futures
import dataclasses
import json
import math
import os
import pathlib
import sys
import time

os.environ.setdefault('MUJOCO_GL', 'osmesa')
# One thread per process: the workers own the cores.
os.environ.setdefault('XLA_FLAGS', '--xla_cpu_multi_thread_eigen=false '
                      'intra_op_parallelism_threads=1')
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))

from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import numpy as np

from agents.ppo import checkpoints
from agents.ppo import config as config_module
from agents.ppo import run_logs
from dmgait import atomic
from dmgait import grasp_bank
from dmgait import task as task_module

_DEFAULTS = config_module.PPOConfig()

# The run.
_TASK = flags.DEFINE_string('task', 'gait_sphere_z', 'Task of the hand domain.')
_NUM_STEPS = flags.DEFINE_integer('num_steps', 5_000_000, 'Environment steps to train for.')
_NUM_WORKERS = flags.DEFINE_integer('num_workers', os.cpu_count(), 'Ray workers collecting experience.')
_SEED = flags.DEFINE_integer('seed', 0, 'Seed of the networks, the workers and their episodes.')
_INIT = flags.DEFINE_enum('init', 'sgs', ['sgs', 'fixed'], 'Initial states: Stable Grasp Sampling or the fixed grasp.')
_OBSERVATIONS = flags.DEFINE_list('observations', ['q', 'q_d', 'c', 't_n', 'n_hat'],
                                  'Observation components the policy sees (the paper\'s ablations).')
_SGS_SECTOR = flags.DEFINE_float('sgs_sector', 120.0, 'Width (degrees) of each finger\'s sector of the SGS annulus (the task\'s default is 40; 72 splits the whole annulus among the five fingers): sectors wider than that overlap and stagger the fingers\' rolls, so that one finger reaches its limit while the others still have range, the state in which a gait lifts it.')
_ACTION_SCALE = flags.DEFINE_float('action_scale', task_module.ACTION_SCALE, 'Set-point change (rad) per control step at action 1 (the task\'s default: 1 rad/s).')
_DROP_PENALTY = flags.DEFINE_float('drop_penalty', 50.0, 'Reward lost on the step that drops the object (0: the paper\'s eq. 2 alone; see docs/lab.md).')
_RUN_DIR = flags.DEFINE_string('run_dir', None, 'Where the run lives; default runs/<task>.')
_RESUME = flags.DEFINE_bool('resume', False, 'Continue the run in --run_dir from its last checkpoint.')
_RAY_ADDRESS = flags.DEFINE_string('ray_address', None, 'An existing Ray cluster; default a local one.')
_CHECKPOINT_EVERY = flags.DEFINE_integer('checkpoint_every', 20, 'Iterations between checkpoints.')
_KEEP_CHECKPOINTS = flags.DEFINE_integer('keep_checkpoints', 3, 'Checkpoints kept.')
_PROGRESS = flags.DEFINE_bool('progress', True, 'Show a progress bar.')
# PPO's hyper-parameters (agents/ppo/config.py documents each).
_UNROLL_LENGTH = flags.DEFINE_integer('unroll_length', _DEFAULTS.unroll_length, 'Steps per worker per iteration.')
_NUM_EPOCHS = flags.DEFINE_integer('num_epochs', _DEFAULTS.num_epochs, 'Passes over each batch.')
_NUM_MINIBATCHES = flags.DEFINE_integer('num_minibatches', _DEFAULTS.num_minibatches, 'Minibatches per pass.')
_POLICY_LAG = flags.DEFINE_integer('policy_lag', _DEFAULTS.policy_lag, 'Updates by which the workers\' policy trails the learner\'s: 0 collects, then learns; 1 collects the next batch while learning from this one.')
_LEARNING_RATE = flags.DEFINE_float('learning_rate', _DEFAULTS.learning_rate, 'Adam step size.')
_MAX_GRAD_NORM = flags.DEFINE_float('max_grad_norm', _DEFAULTS.max_grad_norm, 'Gradient norm clip.')
_DISCOUNT = flags.DEFINE_float('discount', _DEFAULTS.discount, 'Discount gamma.')
_GAE_LAMBDA = flags.DEFINE_float('gae_lambda', _DEFAULTS.gae_lambda, 'GAE lambda.')
_CLIP_EPSILON = flags.DEFINE_float('clip_epsilon', _DEFAULTS.clip_epsilon, 'PPO ratio clip.')
_ENTROPY_COST = flags.DEFINE_float('entropy_cost', _DEFAULTS.entropy_cost, 'Entropy bonus weight.')
_VALUE_COST = flags.DEFINE_float('value_cost', _DEFAULTS.value_cost, 'Value loss weight.')
_NORMALIZE_VALUES = flags.DEFINE_bool('normalize_values', _DEFAULTS.normalize_values, 'Learn standardised returns.')
_HIDDEN_SIZES = flags.DEFINE_list('hidden_sizes', [str(h) for h in _DEFAULTS.hidden_sizes], 'MLP widths.')
_BFLOAT16_MATMULS = flags.DEFINE_bool('bfloat16_matmuls', _DEFAULTS.bfloat16_matmuls, 'The MLPs\' matmuls in bfloat16 (float32 results and weights): a faster update on CPUs with AMX.')
_FINGER_SHARED = flags.DEFINE_bool('finger_shared', None, 'One policy MLP for the five fingers, each acting on its own view of the hand (agents/ppo/fingers.py); z-axis tasks only. Default: on for z-axis tasks, off for the others.')
_FINGER_INDEX = flags.DEFINE_bool('finger_index', _DEFAULTS.finger_index, 'With the finger-shared policy, each finger also sees its index, so the fingers can take turns.')
_INITIAL_LOG_STD = flags.DEFINE_float('initial_log_std', _DEFAULTS.initial_log_std, 'Initial policy log std.')
_NOISE_EXPONENT = flags.DEFINE_float('noise_exponent', _DEFAULTS.noise_exponent, 'Beta of the action noise\'s 1/f^beta spectrum: 0 white (PPO\'s usual), 0.5 or 1 (pink) keep each joint\'s noise going one way for longer.')
_NOVELTY_COST = flags.DEFINE_float('novelty_cost', _DEFAULTS.novelty_cost, 'Weight of a novelty bonus (random network distillation on the policy\'s observations, unit scale) added to each step\'s reward; 0 off (outside the paper).')
_PRIVILEGED_VALUE = flags.DEFINE_bool('privileged_value', _DEFAULTS.privileged_value, 'The value also sees the object\'s state (simulation only); the policy does not.')


def fail(message):
  """A one-line error and exit status 2, not a traceback."""
  print(f'error: {message}', file=sys.stderr)
  sys.exit(2)


def flag_config():
  return config_module.PPOConfig(
      unroll_length=_UNROLL_LENGTH.value, num_epochs=_NUM_EPOCHS.value,
      num_minibatches=_NUM_MINIBATCHES.value, policy_lag=_POLICY_LAG.value,
      learning_rate=_LEARNING_RATE.value,
      max_grad_norm=_MAX_GRAD_NORM.value, discount=_DISCOUNT.value,
      gae_lambda=_GAE_LAMBDA.value, clip_epsilon=_CLIP_EPSILON.value,
      entropy_cost=_ENTROPY_COST.value, value_cost=_VALUE_COST.value,
      normalize_values=_NORMALIZE_VALUES.value,
      hidden_sizes=tuple(int(h) for h in _HIDDEN_SIZES.value),
      bfloat16_matmuls=_BFLOAT16_MATMULS.value,
      finger_shared=bool(_FINGER_SHARED.value),
      finger_index=_FINGER_INDEX.value,
      initial_log_std=_INITIAL_LOG_STD.value, noise_exponent=_NOISE_EXPONENT.value,
      novelty_cost=_NOVELTY_COST.value,
      privileged_value=_PRIVILEGED_VALUE.value)


def main(argv):
  del argv  # Unused.
  run_dir = pathlib.Path(_RUN_DIR.value or f'runs/{_TASK.value}')

  # 1. The run's settings: from the flags, or from the run being resumed.
  if _RESUME.value:
    from agents.ppo import loading  # pylint: disable=g-import-not-at-top
    try:
      settings, config, saved = loading.load_run(run_dir)
    except checkpoints.CheckpointError as e:
      fail(f'cannot resume: {e}')
    if loading.retired_options(settings):
      fail(f'cannot resume: the run used {", ".join(loading.retired_options(settings))}, '
           'which this version no longer has (their code is at commit e3f6785)')
    settings['num_steps'] = _NUM_STEPS.value  # A resumed run may train longer.
  else:
    if checkpoints.list_checkpoints(run_dir / 'checkpoints'):
      fail(f'{run_dir} already holds a run; pass --resume or another --run_dir')
    config = flag_config()
    settings = dict(task=_TASK.value, init=_INIT.value, seed=_SEED.value,
                    drop_penalty=_DROP_PENALTY.value, action_scale=_ACTION_SCALE.value,
                    sgs_sector_deg=_SGS_SECTOR.value,
                    observations=list(_OBSERVATIONS.value),
                    physics=dataclasses.asdict(task_module.PHYSICS), num_steps=_NUM_STEPS.value,
                    num_workers=_NUM_WORKERS.value, ppo=dataclasses.asdict(config))
    saved = None

  # 2. Check the task and its options here, before any worker starts.
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  from agents.ppo import loading  # pylint: disable=g-import-not-at-top
  task_kwargs = loading.task_kwargs(settings, log_observables=config.privileged_value)
  try:
    probe = suite.load('hand', settings['task'], task_kwargs=task_kwargs)
  except ValueError as e:
    fail(e)
  # A missing bank is built once here, with a progress bar, not in every
  # worker; the workers then load it from the cache.
  probe.reset()
  from agents.ppo import collection  # pylint: disable=g-import-not-at-top
  from agents.ppo import fingers  # pylint: disable=g-import-not-at-top
  from acme import specs  # pylint: disable=g-import-not-at-top
  spec = specs.make_environment_spec(probe)
  policy_size = collection.flat_size(probe, collection.observation_keys(probe))
  observation_size = policy_size + collection.flat_size(
      probe, collection.privileged_keys(probe, config))
  action_size = spec.actions.shape[0]
  axis = probe.task.axis
  probe.close()
  try:  # A resumed run keeps its own choice.
    finger_shared = fingers.finger_shared_for(
        config.finger_shared if _RESUME.value else _FINGER_SHARED.value, axis, settings['task'])
  except ValueError as e:
    fail(e)
  if finger_shared != config.finger_shared:
    config = dataclasses.replace(config, finger_shared=finger_shared)
    settings['ppo'] = dataclasses.asdict(config)
  if config.finger_index and not config.finger_shared:
    fail('--finger_index needs the finger-shared policy (--finger_shared)')
  batch_size = settings['num_workers'] * config.unroll_length
  if config.novelty_cost < 0:
    fail(f'--novelty_cost must be >= 0 (0 turns the bonus off), got {config.novelty_cost}')
  if config.noise_exponent < 0:
    fail(f'--noise_exponent must be >= 0 (0 white, 1 pink), got {config.noise_exponent}')
  try:
    collection.check_policy_lag(config.policy_lag)
  except ValueError as e:
    fail(e)
  if batch_size % config.num_minibatches:
    fail(f'workers x unroll_length ({batch_size}) must divide into '
         f'{config.num_minibatches} minibatches')
  run_dir.mkdir(parents=True, exist_ok=True)
  atomic.write_bytes(run_dir / 'config.json', json.dumps(settings, indent=2).encode())

  # 3. The learner's networks, built and compiled in a thread while Ray and the
  # workers start (seconds each); compilations are cached on disk for later runs.
  def build_learner(batches):
    from agents.ppo import learning  # pylint: disable=g-import-not-at-top
    from agents.ppo import networks as networks_module  # pylint: disable=g-import-not-at-top
    learning.cache_compilations(grasp_bank.cache_root() / 'jax')
    networks = networks_module.make_networks(
        action_size, config.hidden_sizes, config.initial_log_std, policy_size,
        config.finger_shared, config.finger_index, config.bfloat16_matmuls)
    built = learning.PPOLearner(networks, config, observation_size, settings['seed'],
                                iterator=batches, policy_input_size=policy_size)
    if saved:
      built.restore(saved['learner'])
    built.warm_up(settings['num_workers'], config.unroll_length, action_size)
    return built

  progress = dict(iteration=0, env_steps=0, wall_time_s=0.0)
  if saved:
    progress = {k: saved[k] for k in progress}
  batches = collection.Batches(
      None, lambda: collection.actor_variables(learner),
      progress['iteration'], config.policy_lag,
      saved.get('pending_variables') if saved else None)
  building = concurrent.futures.ThreadPoolExecutor(1).submit(build_learner, batches)

  # 4. Workers on Ray: an existing cluster, or a local one.
  import ray  # pylint: disable=g-import-not-at-top
  ray.init(address=_RAY_ADDRESS.value, num_cpus=None if _RAY_ADDRESS.value
           else settings['num_workers'], include_dashboard=False,
           log_to_driver=False, logging_level='ERROR')
  batches.workers = [collection.RemoteWorker.remote(settings['task'], task_kwargs, config,
                                                    settings['seed'], i)
                     for i in range(settings['num_workers'])]
  learner = building.result()
  logger = run_logs.MetricsCSV(run_dir / 'metrics.csv',
                               resume_iteration=progress['iteration'] if saved else None)

  def checkpoint():
    checkpoints.save(run_dir / 'checkpoints', progress['iteration'],
                     dict(progress, learner=learner.save(),
                          pending_variables=batches.pending_variables),
                     keep=_KEEP_CHECKPOINTS.value)
    run_logs.plot(run_dir / 'metrics.csv', run_dir / 'learning_curve.png',
                  f'{settings["task"]} ({settings["init"]})')

  # 5. Train: collect, learn, log; checkpoint every few iterations.
  from tqdm import tqdm  # pylint: disable=g-import-not-at-top
  bar = tqdm(total=settings['num_steps'], initial=progress['env_steps'], unit='step',
             disable=not _PROGRESS.value, dynamic_ncols=True)
  last_return = float('nan')
  while progress['env_steps'] < settings['num_steps']:
    start = time.time()
    learner.step()
    seconds = time.time() - start
    progress['iteration'] += 1
    progress['env_steps'] += batch_size
    progress['wall_time_s'] += seconds
    episodes = batches.episodes
    mean = lambda key: float(np.mean([e[key] for e in episodes])) if episodes else math.nan
    if episodes:
      last_return = mean('episode_return')
    logger.write(dict(
        progress, steps_per_second=batch_size / seconds, episodes=len(episodes),
        episode_return=mean('episode_return'), rotation_rad=mean('rotation_rad'),
        rotation_fingertips_rad=mean('rotation_fingertips_rad'),
        drop_rate=mean('dropped'), episode_length=mean('steps'),
        regrasps=mean('regrasps'),
        collect_s=batches.collect_s,
        learn_s=seconds - batches.wait_s, **learner.last_metrics))
    bar.update(batch_size)
    bar.set_postfix(sps=f'{batch_size / seconds:.0f}', ret=f'{last_return:.1f}',
                    rot=f'{mean("rotation_rad"):.2f}')
    if progress['iteration'] % _CHECKPOINT_EVERY.value == 0:
      checkpoint()
  checkpoint()
  bar.close()
  ray.shutdown()


if __name__ == '__main__':
  app.run(main)
