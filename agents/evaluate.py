"""Evaluates a trained policy (its mean action) with physical metrics.

    python agents/evaluate.py --run runs/gait_sphere_z --episodes 20 --json

Episodes last 30 s of simulated time unless the object is dropped. Prints the
return, radians turned about the axis per episode (median, mean), and of them
those turned while three or more fingertips and nothing else hold the object
(the reward's condition; rolling it on the links is not gaiting), the mean w.k
while at least three fingertips hold the object, the drop rate, the mean time
to a drop, the share of steps with 0..5 fingertips on the object, and the
regrasps per episode (a fingertip leaving the object and touching it again
elsewhere on it: what a gait does and an in-grasp twist does not).
"""

import json

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import numpy as np

from agents.ppo import checkpoints
from agents.ppo import evaluation
from dmgait import frames
from dmgait import task as task_module

_RUN = flags.DEFINE_string('run', None, 'Run directory written by run_ppo.py.')
_CHECKPOINT = flags.DEFINE_string('checkpoint', None, 'A checkpoint file; default the run\'s latest.')
_TASK = flags.DEFINE_string('task', None, 'Evaluate on another task (object or axis); default the run\'s.')
_EPISODES = flags.DEFINE_integer('episodes', 20, 'Episodes to run.')
_SEED = flags.DEFINE_integer('seed', 1000, 'Seed of the evaluation episodes.')
_INIT = flags.DEFINE_enum('init', None, ['sgs', 'fixed'], 'Initial states; default the run\'s.')
_TASK_KWARGS = flags.DEFINE_string('task_kwargs', '{}', 'Task options over the run\'s, as suite.load\'s task_kwargs in JSON, e.g. \'{"noise": {"q": 0.05}, "perturbation_force": 1.0}\'.')
_HAND_ORIENTATION = flags.DEFINE_string('hand_orientation', None, 'How the hand is mounted, over the run\'s: up, sideways (palm vertical), down, random (each episode), or its turn in the world as JSON, a rotation matrix or a unit quaternion (w, x, y, z).')
_RANDOMIZATION = flags.DEFINE_enum('randomization', None, ['none', 'train', 'held_out'], 'Physics drawn each episode (dmgait.randomization), over the run\'s.')
_JSON = flags.DEFINE_bool('json', False, 'Print one JSON object instead of a table.')
_VIDEO = flags.DEFINE_string('video', None, 'Write the first episode as an mp4 here.')
_VIDEO_SECONDS = flags.DEFINE_float('video_seconds', 30.0, 'Longest video, in simulated seconds.')
_CAMERA = flags.DEFINE_enum('camera', 'close', list(frames.CAMERAS), 'Camera of the video; the task\'s axis is drawn in.')


def main(argv):
  del argv  # Unused.
  if not _RUN.value:
    cli.fail('--run is required: a run directory written by agents/run_ppo.py')
  cli.check_counts(episodes=_EPISODES.value)
  cli.check_output(_VIDEO.value, '--video')
  try:
    result, frames = evaluation.evaluate_run(
        _RUN.value, _EPISODES.value, _SEED.value, task=_TASK.value,
        checkpoint=_CHECKPOINT.value, init=_INIT.value,
        video_seconds=_VIDEO_SECONDS.value if _VIDEO.value else 0.0, camera=_CAMERA.value,
        **cli.randomization(_RANDOMIZATION.value, cli.hand_orientation(
            _HAND_ORIENTATION.value, cli.task_kwargs(_TASK_KWARGS.value))))
  except (checkpoints.CheckpointError, ValueError) as e:
    cli.fail(e)
  if _VIDEO.value:
    import imageio  # pylint: disable=g-import-not-at-top
    imageio.mimwrite(_VIDEO.value, frames, fps=round(1 / task_module.CONTROL_TIMESTEP))
  if _JSON.value:
    print(json.dumps(result))
    return
  print(f'{result["task"]}: {result["episodes"]} episodes of up to 30 s, policy of iteration '
        f'{result["checkpoint_iteration"]} ({result["env_steps_trained"]:,} steps)')
  print(f'  return (mean)               {result["return_mean"]:9.2f}')
  print(f'  radians turned (median)     {result["rotation_rad_median"]:9.2f}   '
        f'({result["rotation_rad_median"] / (2 * np.pi):.2f} turns)')
  print(f'  radians turned (mean)       {result["rotation_rad_mean"]:9.2f}')
  print('  ... by time (median)        ' + '  '.join(
      f'{t} s: {v:.2f}' for t, v in result['rotation_rad_median_by_time'].items()))
  print(f'  ... by fingertips only      {result["rotation_fingertips_rad_median"]:9.2f}   '
        f'(median; mean {result["rotation_fingertips_rad_mean"]:.2f})')
  print(f'  w.k while held (mean rad/s) {result["angvel_mean"]:9.3f}')
  print(f'  drop rate                   {result["drop_rate"]:9.1%}')
  ttd = result['time_to_drop_s_mean']
  print(f'  time to drop (mean s)       {ttd:9.1f}' if ttd is not None else
        '  time to drop                    none')
  print('  steps with n_c = 0..5       ' +
        ' '.join(f'{v:.0%}' for v in result['contacts_histogram']))
  print(f'  regrasps per episode        {result["regrasps_median"]:9.1f}   '
        f'(median; mean {result["regrasps_mean"]:.1f})')


if __name__ == '__main__':
  app.run(main)
