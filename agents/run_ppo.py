"""Trains a finger-gaiting policy with PPO: Ray workers running Acme loops, one learner.

    python agents/run_ppo.py --task gait_sphere_z --num_steps 5000000

Writes into --run_dir: config.json, metrics.csv (one row per iteration),
learning_curve.png and checkpoints/ (atomic, the last few kept). --resume
continues a run exactly where its last checkpoint left it. PPO's flags are
the fields of `agents/ppo/config.py`'s PPOConfig, which documents each.
"""

import concurrent.futures
import dataclasses
import json
import os
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))

# First: it sets the process's defaults for MuJoCo and JAX.
from agents import cli  # pylint: disable=g-import-not-at-top,g-bad-import-order
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import ray

from agents.ppo import builder as builder_module
from agents.ppo import checkpoints
from agents.ppo import cluster
from agents.ppo import config as config_module
from agents.ppo import fingers
from agents.ppo import loading
from agents.ppo import run_logs
from dmgait import atomic
from dmgait import task as task_module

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
_SINK_COST = flags.DEFINE_float('sink_cost', 0.0, 'Reward lost per control step per metre the object\'s centre is below the grasp centre, in training episodes (docs/lab.md); 0 for none.', lower_bound=0.0)
_PERTURBATION_FORCE = flags.DEFINE_float('perturbation_force', 0.0, 'Random force (N) on the object in training episodes, redrawn at 10 Hz, as Hora trains; 0 for none. Evaluation is without it unless asked (agents/evaluate.py --perturbation_force).', lower_bound=0.0)
_PHYSICS = flags.DEFINE_string('physics', '', 'MuJoCo step and solver settings that differ from every task\'s default (dmgait.task.PHYSICS, 10 ms steps), as key=value pairs: timestep=0.005,iterations=50.')
_RUN_DIR = flags.DEFINE_string('run_dir', None, 'Where the run lives; default runs/<task>.')
_RESUME = flags.DEFINE_bool('resume', False, 'Continue the run in --run_dir from its last checkpoint.')
_INIT_FROM = flags.DEFINE_string('init_from', '', 'Start a new run from another run\'s last networks and normalisers (the same observations and networks), with this run\'s initial exploration noise, as a curriculum: a gait learned on one object tried on another. Steps count from 0; config.json records the source.')
_RAY_ADDRESS = flags.DEFINE_string('ray_address', None, 'An existing Ray cluster; default a local one.')
_CHECKPOINT_EVERY = flags.DEFINE_integer('checkpoint_every', 20, 'Iterations between checkpoints.')
_KEEP_CHECKPOINTS = flags.DEFINE_integer('keep_checkpoints', 3, 'Checkpoints kept.')
_PROGRESS = flags.DEFINE_bool('progress', True, 'Show a progress bar.')
# By default the finger-shared policy where the hand's symmetry holds: z-axis tasks.
config_module.define_flags(finger_shared=None)


def main(argv):
  del argv  # Unused.
  run_dir = pathlib.Path(_RUN_DIR.value or f'runs/{_TASK.value}')

  # 1. The run's settings: from the flags, or from the run being resumed.
  saved = source = None
  if _RESUME.value:
    try:
      # A run stopped before its first checkpoint starts again from its config.
      settings, config, saved = loading.load_run(run_dir, missing_ok=True)
    except checkpoints.CheckpointError as e:
      cli.fail(f'cannot resume: {e}')
    if loading.retired_options(settings):
      cli.fail(f'cannot resume: the run used {", ".join(loading.retired_options(settings))}, '
               'which this version no longer has (their code is at commit e3f6785)')
    settings['num_steps'] = _NUM_STEPS.value  # A resumed run may train longer.
  elif checkpoints.list_checkpoints(run_dir / 'checkpoints'):
    cli.fail(f'{run_dir} already holds a run; pass --resume or another --run_dir')
  else:
    try:
      physics = task_module.PhysicsOptions.of(task_module.parse_physics(_PHYSICS.value))
    except ValueError as e:
      cli.fail(f'--physics: {e}')
    settings = dict(task=_TASK.value, init=_INIT.value, seed=_SEED.value,
                    drop_penalty=_DROP_PENALTY.value, action_scale=_ACTION_SCALE.value,
                    sgs_sector_deg=_SGS_SECTOR.value, observations=list(_OBSERVATIONS.value),
                    perturbation_force=_PERTURBATION_FORCE.value, sink_cost=_SINK_COST.value,
                    physics=dataclasses.asdict(physics), num_steps=_NUM_STEPS.value,
                    num_workers=_NUM_WORKERS.value)
    if _INIT_FROM.value:
      try:
        source = loading.load_run(_INIT_FROM.value)
      except checkpoints.CheckpointError as e:
        cli.fail(f'--init_from: {e}')
      settings['init_from'] = dict(run=_INIT_FROM.value, task=source[0]['task'],
                                   env_steps=source[2]['env_steps'])

  # 2. The task and the config, checked before any worker starts; a missing
  # grasp bank is built here once, with a progress bar, not in every worker.
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  try:
    probe = suite.load('hand', settings['task'],
                       task_kwargs=loading.task_kwargs(settings, log_observables=True))
    if not _RESUME.value:  # A resumed run keeps its own config.
      config = config_module.from_flags(finger_shared=fingers.finger_shared_for(
          flags.FLAGS.finger_shared, probe.task.axis, settings['task']))
      settings['ppo'] = dataclasses.asdict(config)
      if source:
        loading.check_same_networks(source, settings)
    builder = builder_module.PPOBuilder(
        config, builder_module.environment_sizes(probe, config), settings['task'],
        loading.training_task_kwargs(settings, log_observables=config.privileged_value),
        settings['seed'], settings['num_workers'])
  except ValueError as e:
    cli.fail(e)
  probe.reset()
  probe.close()
  run_dir.mkdir(parents=True, exist_ok=True)
  atomic.write_bytes(run_dir / 'config.json', json.dumps(settings, indent=2).encode())

  # 3. The learner, built and compiled in a thread while Ray and the workers start.
  progress = dict(iteration=0, env_steps=0, wall_time_s=0.0)
  if saved:
    progress = {k: saved[k] for k in progress}
  batches = builder.make_batches(lambda: learner, progress['iteration'],
                                 saved and saved.get('pending_variables'))
  building = concurrent.futures.ThreadPoolExecutor(1).submit(
      builder.make_learner, batches, saved and saved['learner'], source and source[2]['learner'])
  try:
    cluster.start(_RAY_ADDRESS.value, settings['num_workers'])
  except cluster.ClusterError as e:
    cli.fail(e)
  batches.workers = builder.make_workers()
  learner = building.result()
  logger = run_logs.MetricsCSV(run_dir / 'metrics.csv',
                               resume_iteration=progress['iteration'] if saved else None)

  def checkpoint():
    checkpoints.save(run_dir / 'checkpoints', progress['iteration'],
                     dict(progress, learner=learner.save(),
                          pending_variables=batches.pending_variables),
                     keep=_KEEP_CHECKPOINTS.value)
    run_logs.plot(run_dir / 'metrics.csv', run_dir / 'learning_curve.png',
                  f'{settings["task"]} ({settings["init"]})',
                  run_logs.episode_seconds(config))

  # 4. Train: collect, learn, log; checkpoint every few iterations.
  from tqdm import tqdm  # pylint: disable=g-import-not-at-top
  bar = tqdm(total=settings['num_steps'], initial=progress['env_steps'], unit='step',
             disable=not _PROGRESS.value, dynamic_ncols=True)
  batch_size = settings['num_workers'] * config.unroll_length
  while progress['env_steps'] < settings['num_steps']:
    start = time.time()
    learner.step()
    seconds = time.time() - start
    progress['iteration'] += 1
    progress['env_steps'] += batch_size
    progress['wall_time_s'] += seconds
    row = run_logs.iteration_row(progress, batches, learner.last_metrics, batch_size, seconds)
    logger.write(row)
    bar.update(batch_size)
    bar.set_postfix(sps=f'{row["steps_per_second"]:.0f}', ret=f'{row["episode_return"]:.1f}',
                    rot=f'{row["rotation_rad"]:.2f}')
    if progress['iteration'] % _CHECKPOINT_EVERY.value == 0:
      checkpoint()
  checkpoint()
  bar.close()
  ray.shutdown()


if __name__ == '__main__':
  app.run(main)
