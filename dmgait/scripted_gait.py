"""A scripted finger gait about the hand's z axis: proof that the hand can gait.

A reference controller, not a policy of the paper's kind: it reads the object's
pose at the start of the episode (privileged) and drives the set-points to
fingertip targets by inverse kinematics. From the fixed grasp it repeats two
phases: every fingertip slides `stroke` rad around the object, turning it; then
the fingers move back in groups that leave at least three on the object, each
one out by `lift`, back around, and in again. Learned policies can be compared
with it on the same task:

    python -m dmgait.scripted_gait --task gait_sphere_z
"""

from absl import app
from absl import flags
import numpy as np

from dmgait import geometry
from dmgait import grasp
from dmgait import inverse_kinematics
from dmgait import metrics
from dmgait import suite

# Fingers moved back together: never two neighbours, so three or more hold.
GROUPS = ((0, 2), (1, 3), (4,))


class ScriptedGait:
  """A policy (timestep -> action) that finger-gaits the object about z."""

  def __init__(self, env, stroke=0.7, speed=0.035, lift=0.008, press=0.1,
               groups=GROUPS, recentre=0.0):
    """Builds the controller for one environment.

    Args:
      env: a dmgait environment of a z-axis task with the fixed initial grasp.
      stroke: how far (rad) the fingertips slide around the object per gait.
      speed: how far (rad) they slide per control step.
      lift: how far (m) a fingertip moves out of contact to go back. Each gait
        lifts the sphere a little; with 12 mm it climbed out of the grasp
        before 30 s at 5 and 10 ms physics steps, with 8 mm it stays.
      press: the fraction of the touching distance a fingertip presses in.
      groups: the fingers moved back together, in order.
      recentre: 0 plays the gait about the grasp centre, open loop. Above 0,
        every step centres the fingertip targets on the object where it is,
        moved this fraction of the way back to the grasp centre: the gait then
        follows an object that a grasp of Stable Grasp Sampling holds off
        centre, and brings it back (privileged: it reads the object's position).
    """
    if not np.allclose(env.task.axis, (0.0, 0.0, 1.0)):
      raise ValueError(f'The scripted gait turns objects about z; the task axis is '
                       f'{env.task.axis}.')
    self._env = env
    self._stroke, self._speed, self._lift, self._press = stroke, speed, lift, press
    self._groups = [list(group) for group in groups]
    self._recentre = recentre
    self._plan = None

  def __call__(self, timestep):
    if timestep.first() or self._plan is None:
      self._plan = self._gait()
    return next(self._plan)

  def _gait(self):
    """Yields the actions of one episode."""
    physics, task = self._env.physics, self._env.task
    hand = task.hand
    ik = inverse_kinematics.FingertipIK(physics, hand)
    frame = physics.bind(hand.palm_frame)
    frame_pos, frame_rot = frame.xpos.copy(), frame.xmat.reshape(3, 3).copy()
    # The fixed grasp holds the object at the grasp centre in its canonical pose.
    centre = np.array(grasp.GRASP_CENTRE)
    azimuth = np.array(hand.finger_azimuths, float)
    touching = task.initializer.touching_distances(
        physics, centre, np.array([1.0, 0.0, 0.0, 0.0]), geometry.directions(azimuth))
    pressed, lifted = (1.0 - self._press) * touching, touching + self._lift
    radius = pressed.copy()

    obj = physics.bind(task.object.geom)

    def joint_targets():
      middle = centre
      if self._recentre:
        held = (obj.xpos - frame_pos) @ frame_rot
        middle = held + self._recentre * (centre - held)
      targets = middle + radius[:, None] * geometry.directions(azimuth)
      return ik.solve(frame_pos + targets @ frame_rot.T)

    def drive(steps):
      joints = None
      for _ in range(steps):
        if joints is None or self._recentre:  # Solved once, or every step.
          joints = joint_targets()
        yield np.clip((joints - hand.joint_setpoints(physics)) / task.action_scale,
                      -1.0, 1.0)

    yield from drive(10)
    while True:
      for _ in range(round(self._stroke / self._speed)):
        azimuth += self._speed
        yield from drive(1)
      for group in self._groups:
        radius[group] = lifted[group]
        yield from drive(4)
        azimuth[group] -= self._stroke
        yield from drive(6)
        radius[group] = pressed[group]
        yield from drive(5)


def main(argv):
  del argv  # Unused.
  task = flags.FLAGS.task
  try:
    env = metrics.PhysicalMetrics(suite.load('hand', task, task_kwargs=dict(init='fixed')))
    policy = ScriptedGait(env)
  except ValueError as e:
    raise SystemExit(f'error: {e}') from None
  for episode in range(flags.FLAGS.episodes):
    timestep = env.reset()
    while not timestep.last():
      timestep = env.step(policy(timestep))
    summary = env.summary()
    print(f'{task} episode {episode}: {summary["rotation_rad"]:.2f} rad turned '
          f'in {summary["steps"] * env.control_timestep():.1f} s, '
          f'{"dropped at %.1f s" % summary["time_to_drop_s"] if summary["dropped"] else "held"}, '
          f'{summary["regrasps"]} regrasps; '
          f'radians by every {metrics.MARK_SECONDS:g} s: '
          + ' '.join(f'{r:.2f}' for r in summary['rotation_marks']))
  env.close()


if __name__ == '__main__':
  # Defined here, not on import: `dmgait.render` imports the controller.
  flags.DEFINE_string('task', 'gait_sphere_z', 'A z-axis task of the hand domain.')
  flags.DEFINE_integer('episodes', 1, 'Episodes (the fixed start makes them alike).')
  app.run(main)
