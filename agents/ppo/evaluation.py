"""Greedy-policy rollouts and their physical summary, for evaluations and studies."""

import numpy as np

from agents.ppo import loading
from dmgait import frames as frames_module
from dmgait import metrics
from dmgait import task as task_module


def rollouts(env, actor, episodes, video_seconds=0.0, camera='close'):
  """Runs `episodes` of `actor` on a `metrics.PhysicalMetrics` environment.

  Returns each episode's summary (with its return) and the first episode's
  frames from `camera`, up to `video_seconds` of simulated time, captioned
  with the time and the radians turned.
  """
  summaries, frames = [], []
  for episode in range(episodes):
    timestep = env.reset()
    total = 0.0
    while not timestep.last():
      if episode == 0 and len(frames) * env.control_timestep() < video_seconds:
        caption = f'{env.physics.time():4.1f} s, {env.rotation:+.2f} rad'
        frames.append(frames_module.render(env.physics, env.task, camera, caption))
      timestep = env.step(actor.select_action(timestep.observation))
      total += timestep.reward
    summaries.append(dict(env.summary(), episode_return=total))
  return summaries, frames


def report(episodes):
  """The medians, means and rates of a list of episode summaries."""
  rotations = np.array([e['rotation_rad'] for e in episodes])
  fingertip_rotations = np.array([e['rotation_fingertips_rad'] for e in episodes])
  # A dropped object turns no further: its last reading stands for later marks.
  marks = round(task_module.TIME_LIMIT / metrics.MARK_SECONDS)
  by_time = np.median([(e['rotation_marks'] + [e['rotation_rad']] * marks)[:marks]
                       for e in episodes], axis=0)
  drops = [e['time_to_drop_s'] for e in episodes if e['dropped']]
  contacts = np.sum([e['contacts'] for e in episodes], axis=0)
  regrasps = [e['regrasps'] for e in episodes]
  return dict(
      episodes=len(episodes),
      return_mean=float(np.mean([e['episode_return'] for e in episodes])),
      rotation_rad_median=float(np.median(rotations)),
      rotation_rad_mean=float(np.mean(rotations)),
      rotation_fingertips_rad_median=float(np.median(fingertip_rotations)),
      rotation_fingertips_rad_mean=float(np.mean(fingertip_rotations)),
      rotation_rad_median_by_time={
          f'{(i + 1) * metrics.MARK_SECONDS:g}': float(v) for i, v in enumerate(by_time)},
      angvel_mean=float(np.mean([e['angvel_held'] for e in episodes])),
      drop_rate=len(drops) / len(episodes),
      time_to_drop_s_mean=float(np.mean(drops)) if drops else None,
      contacts_histogram=(contacts / max(contacts.sum(), 1)).round(4).tolist(),
      regrasps_median=float(np.median(regrasps)), regrasps_mean=float(np.mean(regrasps)),
      divergences=sum(e['diverged'] for e in episodes),
      # Each episode's, in order: what a statistic over seeds or a check against
      # a fresh evaluation needs.
      episode_rotation_rad=rotations.tolist(),
      episode_dropped=[bool(e['dropped']) for e in episodes])


def evaluate_run(run_dir, episodes, seed, task=None, checkpoint=None, init=None,
                 video_seconds=0.0, camera='close', **task_overrides):
  """Evaluates a run's greedy policy on its task, or on `task` (another object or axis).

  `task_overrides` are task options over the run's own (`loading.task_kwargs`).
  Returns (result, frames): `report`'s
  numbers with what was evaluated, and the first episode's frames.

  Raises:
    checkpoints.CheckpointError: the run or its checkpoint is missing or corrupt.
    ValueError: the task or an option is not one the suite allows.
  """
  settings, config, saved = loading.load_run(run_dir, checkpoint)
  # Here, not at the top: the figures import this module without loading MuJoCo or Ray.
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  from agents.ppo import collection  # pylint: disable=g-import-not-at-top
  task = task or settings['task']
  task_kwargs = loading.task_kwargs(settings, init, random=seed, **task_overrides)
  env = metrics.PhysicalMetrics(suite.load(
      'hand', task, task_kwargs=task_kwargs,
      environment_kwargs=dict(raise_exception_on_physics_error=False)))
  try:
    keys = collection.observation_keys(env)
    actor = loading.greedy_actor(config, saved, keys, env.action_spec().shape[0])
    summaries, frames = rollouts(env, actor, episodes, video_seconds, camera)
  finally:
    env.close()
  result = dict(task=task, run=str(run_dir), checkpoint_iteration=int(saved['iteration']),
                env_steps_trained=int(saved['env_steps']), **report(summaries),
                noise=task_kwargs.get('noise', {}),
                hand_orientation=task_kwargs.get('hand_orientation', 'up'),
                randomization=task_kwargs.get('randomization'),
                perturbation_force=task_kwargs.get('perturbation_force', 0.0))
  return result, frames
