"""Known loads on the hand, to check the simulated touch against them.

Used by the touch tests and by the physics-step study (`agents/physics_study.py`).
"""

import mujoco
import numpy as np


def fingers_straight(env):
  """Opens every finger straight up, set-points too, with nothing touching."""
  physics = env.physics
  hand = env.task.hand
  index = np.array(physics.bind(hand.joints).qposadr)
  physics.data.qpos[index] = 0.0
  physics.data.qvel[:] = 0.0
  hand.set_joint_setpoints(physics, np.zeros(len(index)))


def press(env, finger, direction, force, seconds=0.3):
  """Rests the cube on fingertip `finger` and pushes it along -direction.

  Gravity is off so that `force` is the only load; the cube's face is square to
  `direction`, centred on the fingertip. Steps the physics alone (the task would
  end the episode, as the cube is out of the grasp), then refreshes the touch.

  Returns:
    The fingertip's bound geom and its radius.
  """
  physics = env.physics
  physics.model.opt.gravity[:] = 0.0
  fingers_straight(env)
  physics.forward()
  tip = physics.bind(env.task.hand.fingertips[finger])
  radius = float(tip.size[0])
  obj = env.task.object
  start = obj.qpos_address
  half = float(physics.bind(obj.geom).size[0])
  direction = np.asarray(direction, float) / np.linalg.norm(direction)
  physics.data.qpos[start:start + 3] = tip.xpos + (radius + half - 1e-4) * direction
  # Turn the cube so that its local -z face looks along -direction.
  quat = np.zeros(4)
  z = np.array([0.0, 0.0, 1.0])
  axis = np.cross(z, direction)
  angle = np.arccos(np.clip(z @ direction, -1, 1))
  if np.linalg.norm(axis) < 1e-9:
    axis = np.array([1.0, 0, 0])
  mujoco.mju_axisAngle2Quat(quat, axis / np.linalg.norm(axis), angle)
  physics.data.qpos[start + 3:start + 7] = quat
  physics.data.xfrc_applied[obj.body_id, :3] = -force * direction
  physics.step(int(round(seconds / physics.timestep())))
  physics.forward()
  env.task.hand.after_step(physics, env.random_state)
  return tip, radius
