"""Re-orients an object by sequencing its axis policies, and measures it.

    python agents/reorient.py --object cube --episodes 50

Runs `agents/sequencer.py` on `reorient_<object>` with the pair of axis
policies and the options of `runs/reorient/<object>/pair.json`, each flag
below overriding its entry, at the rates measured in each run's
`evaluation.json` (median radians per 30 s). For each sensing (the object's
pose, or the hand's own) it prints the success rate within the task's 60 s
(within --tolerance, and settled under --settled_speed where given; with
--consecutive, the goals reached in a row),
the time to success against the plan's time at those rates, the drops (and
which policy was acting), and the final orientation error.
"""

import json
import pathlib

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import numpy as np

from agents import sequencer as sequencer_module
from agents.ppo import checkpoints
from agents.ppo import loading
from dmgait import frames
from dmgait import objects
from dmgait import reorientation
from dmgait import task as task_module

_OBJECT = flags.DEFINE_enum('object', 'sphere', list(objects.SHAPES), 'The object to re-orient.')
_EPISODES = flags.DEFINE_integer('episodes', 50, 'Episodes per sensing.')
_TARGETS = flags.DEFINE_enum('targets', 'uniform', list(reorientation.TARGETS), 'Target orientations: uniform over rotations, at least 90 degrees away (far), or about z alone.')
_SENSING = flags.DEFINE_list('sensing', list(sequencer_module.SENSING), 'What tells a turn is made: the object\'s pose (object) or the hand\'s own sensing (hand); each is reported.')
_Z_RUN = flags.DEFINE_string('z_run', None, 'The z-axis gait policy\'s run; default the pair\'s (runs/reorient/<object>/pair.json).')
_X_RUN = flags.DEFINE_string('x_run', None, 'The x-axis pivoting policy\'s run; default the pair\'s.')
_MIRRORED = flags.DEFINE_bool('mirrored', None, 'Also run each policy\'s mirror image (dmgait/mirror.py), which turns about the opposite axis, so that every turn can go the shorter way round; default the pair\'s.')
_LIFT = flags.DEFINE_bool('lift', None, 'With the object\'s pose: before each switch of axis, first carry an object that has sunk in the grasp back up to the grasp centre\'s height (sequencer.Lift); default the pair\'s.')
_REGRASP_AXES = flags.DEFINE_list('regrasp_axes', None, 'With the object\'s pose: the axes (of z and x) whose stalled turns are handed to the other axis\'s policy to regrasp; a stalled turn about another goes on; default the pair\'s.')
_INIT = flags.DEFINE_enum('init', 'sgs', ['sgs', 'fixed'], 'Initial grasps: Stable Grasp Sampling or the fixed grasp.')
_SEED = flags.DEFINE_integer('seed', 2000, 'Seed of the episodes (the same targets for every sensing).')
_VIDEO = flags.DEFINE_string('video', None, 'Write the first episode of the first sensing as an mp4 here.')
_TOLERANCE = flags.DEFINE_float('tolerance', reorientation.TOLERANCE, 'A target is reached within this angle (rad): 0.4 as Dactyl and Visual Dexterity, 0.1 as DeXtreme and MuJoCo Playground.')
_SETTLED_SPEED = flags.DEFINE_float('settled_speed', None, 'A target is reached only with the object turning slower than this (rad/s; Visual Dexterity: 0.5); default any speed.')
_CONSECUTIVE = flags.DEFINE_bool('consecutive', False, f'Consecutive goals, as Dactyl counts them: a new uniform target after each success, until a drop, a goal not reached in {reorientation.GOAL_TIME_LIMIT:g} s, or {reorientation.MAX_SUCCESSES} successes.')
_HAND_ORIENTATION = flags.DEFINE_string('hand_orientation', None, 'How the hand is mounted, over the policies\': up, sideways (palm vertical), down, random (each episode), or its turn in the world as JSON, a rotation matrix or a unit quaternion (w, x, y, z).')
_JSON = flags.DEFINE_bool('json', False, 'Print one JSON object instead of a table.')

# The task options both policies must share: they act in one environment.
_SHARED_SETTINGS = ('observations', 'physics', 'action_scale')


def load_runs(runs):
  """Each axis's (config, saved state) and measured rate (rad/s), and their shared settings."""
  policies, rates, settings = {}, {}, {}
  for axis, run in runs.items():
    settings[axis], config, saved = loading.load_run(run)
    policies[axis] = (config, saved)
    try:
      evaluation = json.loads((pathlib.Path(run) / 'evaluation.json').read_text())
    except (OSError, ValueError):
      cli.fail(f'{run} has no evaluation.json to take its rate from; make it with: '
               f'python agents/evaluate.py --run {run} --episodes 20 --json > '
               f'{run}/evaluation.json')
    rates[axis] = evaluation['rotation_rad_median'] / task_module.TIME_LIMIT
    if rates[axis] <= 0:
      cli.fail(f'{run} does not turn its object (median {evaluation["rotation_rad_median"]:.2f} '
               'rad per 30 s): it cannot make a turn')
  for key in _SHARED_SETTINGS:
    values = {axis: s['task_kwargs'][key] for axis, s in settings.items()}
    if len({json.dumps(v, sort_keys=True) for v in values.values()}) > 1:
      cli.fail(f'the axis policies were trained with different {key}: {values}')
  return policies, rates, settings['z']


def episode(env, sequencer, video=None):
  """One episode of `sequencer`; its summary, and its frames into `video` if a list."""
  timestep = env.reset()
  sequencer.observe_first(timestep)
  acting, taken_over = {}, 0.0  # Seconds each axis's policy acted; when the last took over.
  while not timestep.last():
    before = sequencer.axis
    action = sequencer.select_action(timestep.observation)
    if sequencer.axis != before:
      taken_over = float(env.physics.time())
    if sequencer.axis:
      acting[sequencer.axis] = acting.get(sequencer.axis, 0.0) + task_module.CONTROL_TIMESTEP
    timestep = env.step(action)
    sequencer.observe(action, timestep)
    if video is not None:
      axis = sequencer_module.AXES.get(sequencer.axis, env.task.axis)
      caption = (f'{env.physics.time():4.1f} s, error '
                 f'{float(timestep.observation["orientation_error"]):.2f} rad')
      video.append(frames.render(env.physics, env.task, 'close', caption, axis=axis))
  return dict(success=bool(env.task.successes), seconds=float(env.physics.time()),
              successes=env.task.successes, goal_seconds=list(env.task.goal_seconds),
              dropped=bool(env.task.grasp_state.dropped),
              final_error_rad=float(timestep.observation['orientation_error']),
              predicted_seconds=sequencer.predicted_seconds,
              planned_turns=[list(t) for t in sequencer.planned_turns],
              turns_made=sequencer.turns_made,
              switch_wait_steps=sequencer.waits, stalls=sequencer.stalls,
              lift_steps=sequencer.lifts,
              acting_seconds=acting,
              last_axis=sequencer.axis,
              seconds_since_take_over=float(env.physics.time()) - taken_over)


def report(episodes, axes):
  successes = [e for e in episodes if e['success']]
  drops = [e for e in episodes if e['dropped']]
  return dict(
      episodes=len(episodes),
      success_rate=len(successes) / len(episodes),
      seconds_to_success_median=(float(np.median([e['seconds'] for e in successes]))
                                 if successes else None),
      over_predicted_median=(float(np.median([e['seconds'] / max(e['predicted_seconds'], 0.05)
                                              for e in successes])) if successes else None),
      predicted_seconds_median=float(np.median([e['predicted_seconds'] for e in episodes])),
      drop_rate=len(drops) / len(episodes),
      # Which policy held the object when it fell, and for how long it had.
      drops_by_axis={axis: sum(e['last_axis'] == axis for e in drops)
                     for axis in axes},
      seconds_since_take_over_at_drop_median=(float(np.median(
          [e['seconds_since_take_over'] for e in drops])) if drops else None),
      final_error_rad_median=float(np.median([e['final_error_rad'] for e in episodes])),
      # Goals reached per episode (one at most but with --consecutive), and each one's time.
      consecutive_successes_median=float(np.median([e['successes'] for e in episodes])),
      consecutive_successes_mean=float(np.mean([e['successes'] for e in episodes])),
      seconds_to_goal_median=(float(np.median([s for e in episodes for s in e['goal_seconds']]))
                              if successes else None))


def chosen(shape):
  """The runs and options of `shape`'s re-orientation: its pair.json's, the flags' over them."""
  try:
    pair = sequencer_module.pair(shape)
  except ValueError as e:
    cli.fail(e)
  runs = dict(z=_Z_RUN.value or pair['z'])
  if _TARGETS.value != 'z':  # Turns off the z axis need the pivoting policy.
    runs['x'] = _X_RUN.value or pair['x']
  given = dict(mirrored=_MIRRORED.value, lift=_LIFT.value, regrasp_axes=_REGRASP_AXES.value)
  return runs, {k: pair[k] if v is None else v for k, v in given.items()}


def measure(shape, runs, goals, mirrored, lift, regrasp_axes):
  """Each sensing's report over the same targets, the rates, and the first episode's frames."""
  from dmgait import suite  # pylint: disable=g-import-not-at-top
  from agents.ppo import collection  # pylint: disable=g-import-not-at-top
  try:
    policies, rates, settings = load_runs(runs)
  except checkpoints.CheckpointError as e:
    cli.fail(f'{e}; train the axis policies first (agents/run_ppo.py)')

  def make_env():
    return suite.load('hand', f'reorient_{shape}', task_kwargs=loading.task_kwargs(
        settings, _INIT.value, targets=_TARGETS.value, random=_SEED.value, **goals))

  env = make_env()
  keys, action_size = collection.observation_keys(env), env.action_spec().shape[0]
  env.close()
  actors = {axis: loading.greedy_actor(config, saved, keys, action_size)
            for axis, (config, saved) in policies.items()}
  if mirrored:
    actors, rates = sequencer_module.with_mirrors(actors, rates)
  results, video = {}, []
  for sensing in _SENSING.value:
    env = make_env()  # The same seed: the same targets for each sensing.
    lifter = (sequencer_module.Lift(env.physics, env.task.hand, env.task.action_scale)
              if lift and sensing == 'object' else None)
    sequencer = sequencer_module.Sequencer(actors, rates, sensing, lifter, regrasp_axes,
                                           _TOLERANCE.value, _CONSECUTIVE.value)
    episodes = [episode(env, sequencer, video if _VIDEO.value and i == 0 and not results
                        else None) for i in range(_EPISODES.value)]
    env.close()
    results[sensing] = dict(report(episodes, rates), episodes_detail=episodes)
  return results, rates, video


def print_table(result):
  goals = (f'consecutive goals of up to {reorientation.GOAL_TIME_LIMIT:.0f} s each'
           if result['consecutive'] else f'up to {reorientation.TIME_LIMIT:.0f} s')
  settled = (f' at under {result["settled_speed"]:g} rad/s' if result['settled_speed']
             else '')
  print(f'reorient_{result["object"]}, {result["targets"]} targets within '
        f'{result["tolerance"]:g} rad{settled}, {_EPISODES.value} episodes of {goals}'
        f'{", mirrored" if result["mirrored"] else ""}'
        f'{", lifts (object sensing)" if result["lift"] else ""}, regrasps of stalled turns '
        f'about {", ".join(result["regrasp_axes"]) or "no axis"}; rates ' +
        ', '.join(f'{axis} {rate:.2f} rad/s' for axis, rate in result['rates_rad_per_s'].items()))
  for sensing, r in result['sensing'].items():
    seconds, ratio = r['seconds_to_success_median'], r['over_predicted_median']
    by_axis = ', '.join(f'{axis} {n}' for axis, n in r['drops_by_axis'].items())
    print(f'  sensing {sensing:6s}: success {r["success_rate"]:5.0%}, drops {r["drop_rate"]:4.0%} '
          f'({by_axis}), '
          f'time to success {"-" if seconds is None else format(seconds, ".1f") + " s"} '
          f'(median; planned {r["predicted_seconds_median"]:.1f} s, ratio '
          f'{"-" if ratio is None else format(ratio, ".2f")}), '
          f'final error {r["final_error_rad_median"]:.2f} rad' + (
              f', consecutive successes {r["consecutive_successes_median"]:g} (median; mean '
              f'{r["consecutive_successes_mean"]:.1f})' if result['consecutive'] else ''))


def main(argv):
  del argv  # Unused.
  shape = _OBJECT.value
  cli.check_counts(episodes=_EPISODES.value)
  cli.check_output(_VIDEO.value, '--video')
  unknown = set(_SENSING.value) - set(sequencer_module.SENSING)
  if unknown or not _SENSING.value:
    cli.fail(f'--sensing takes {", ".join(sequencer_module.SENSING)}, got {_SENSING.value}')
  if not set(_REGRASP_AXES.value or ()) <= {'z', 'x'}:
    cli.fail(f'--regrasp_axes takes z and x, or nothing for no regrasps; got {_REGRASP_AXES.value}')
  # The task's options of the goals and the mounting, checked before any work.
  goals = dict(tolerance=_TOLERANCE.value, **cli.hand_orientation(_HAND_ORIENTATION.value, {}))
  if not 0 < _TOLERANCE.value < np.pi:
    cli.fail(f'--tolerance must be an angle in (0, pi) rad, got {_TOLERANCE.value}')
  if _SETTLED_SPEED.value is not None and not _SETTLED_SPEED.value > 0:
    cli.fail(f'--settled_speed must be > 0 (rad/s), got {_SETTLED_SPEED.value}')
  if _SETTLED_SPEED.value is not None:
    goals['settled_speed'] = _SETTLED_SPEED.value
  if _CONSECUTIVE.value:
    goals['consecutive'] = True
  runs, options = chosen(shape)
  results, rates, video = measure(shape, runs, goals, **options)
  if _VIDEO.value:
    import imageio  # pylint: disable=g-import-not-at-top
    imageio.mimwrite(_VIDEO.value, video, fps=round(1 / task_module.CONTROL_TIMESTEP))
  result = dict(object=shape, targets=_TARGETS.value, runs=runs, rates_rad_per_s=rates,
                mirrored=options['mirrored'], lift=options['lift'],
                regrasp_axes=list(options['regrasp_axes']), seed=_SEED.value,
                hand_orientation=goals.get('hand_orientation', 'up'), tolerance=_TOLERANCE.value,
                settled_speed=_SETTLED_SPEED.value, consecutive=_CONSECUTIVE.value,
                sensing=results)
  if _JSON.value:
    print(json.dumps(result))
  else:
    print_table(result)


if __name__ == '__main__':
  app.run(main)
