"""Reports on the initial-state distributions: SGS acceptance, contacts, stability.

    python -m dmgait.grasp_report --axis z --grasps 100

For each object, and each of `--hand_orientations` (up by default; sideways
and down settle their grasps under their own gravity): the SGS acceptance rate and fingertip-contact histogram of its
bank, the share of banked grasps still holding the object after `--hold`
seconds of zero action, and whether the fixed five-finger grasp holds for the
whole episode.
"""

import itertools

from absl import app
from absl import flags
import numpy as np

from dmgait import hand_orientation
from dmgait import objects
from dmgait import suite
from dmgait import task

def seconds_held(env, limit):
  """Runs zero actions from the current reset; returns seconds until the drop."""
  zero = np.zeros(env.action_spec().shape)
  steps = int(round(limit / env.control_timestep()))
  for step in range(steps):
    if env.step(zero).last() and env.task.grasp_state.dropped:
      return step * env.control_timestep()
  return limit


def main(argv):
  del argv  # Unused.
  print(f'{"task":24s} {"accept":>7s}  contacts 0..5 of banked grasps'
        f'   held {flags.FLAGS.hold:g} s   fixed grasp held')
  for shape, orientation in itertools.product(flags.FLAGS.shapes,
                                              flags.FLAGS.hand_orientations):
    name = f'gait_{shape}_{flags.FLAGS.axis}'
    options = dict(random=0, hand_orientation=orientation)
    env = suite.load('hand', name, task_kwargs=options)
    env.reset()
    sampler = env.task.initializer
    held = 0
    count = min(flags.FLAGS.grasps, len(sampler.bank['qpos']))
    for i in range(count):
      env.reset()
      sampler.restore(env.physics, i)  # Grasp i, not a random draw.
      held += seconds_held(env, flags.FLAGS.hold) >= flags.FLAGS.hold
    fixed = suite.load('hand', name, task_kwargs=dict(options, init='fixed'))
    fixed.reset()
    fixed_held = seconds_held(fixed, task.TIME_LIMIT)
    histogram = ' '.join(f'{n:4d}' for n in sampler.contact_histogram)
    print(f'{name + ", " + orientation:24s} {sampler.acceptance_rate:7.1%}  {histogram}'
          f'      {held / count:6.1%} of {count}    {fixed_held:.1f} s')
    env.close()
    fixed.close()


if __name__ == '__main__':
  # Defined here, not on import: the physics-step study imports `seconds_held`.
  flags.DEFINE_enum('axis', 'z', ['x', 'y', 'z'], 'Axis of the tasks to report.')
  flags.DEFINE_integer('grasps', 100, 'Banked grasps to test for stability.')
  flags.DEFINE_float('hold', 10.0, 'Seconds of zero action a grasp must survive.')
  flags.DEFINE_list('shapes', list(objects.SHAPES), 'Objects to report.')
  flags.DEFINE_list('hand_orientations', ['up'], 'Hand orientations to report, of '
                    f'{", ".join(hand_orientation.NAMED)}: each with its grasps settled under '
                    'its gravity.')
  app.run(main)
