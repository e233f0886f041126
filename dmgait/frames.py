"""Video frames of a task: the task's axis drawn through the grasp, and a caption.

An arrow beside the object points along +k: the object should turn about it
by the right-hand rule. It is drawn into the scene at render time, so the model, and with
it the grasp banks' keys, stay as they are.
"""

from dm_control.mujoco import engine
import mujoco
import numpy as np

from dmgait import grasp

HEIGHT, WIDTH = 480, 640
# The arena's cameras: 'close' looks at the grasp from above the hand's +x, -y
# side, 'top' down -z (a turn about z turns in its frame), 'side' along -x.
CAMERAS = ('close', 'top', 'side')
# The arrow starts just outside the largest object and points away from it.
_ARROW_FROM, _ARROW_TO = 0.045, 0.11  # m along k from the grasp centre.
_ARROW_RGBA = np.array([0.15, 0.45, 0.95, 0.8], np.float32)


def axis_name(axis):
  """'+z', '-x' for a coordinate axis; the rounded vector otherwise."""
  axis = np.asarray(axis, float)
  index = int(np.argmax(np.abs(axis)))
  if np.isclose(abs(axis[index]), 1.0):
    return ('+' if axis[index] > 0 else '-') + 'xyz'[index]
  return str(np.round(axis, 2).tolist())


def _draw_axis(axis):
  # The palm, and so the hand frame, sits at the world's origin.
  centre = np.asarray(grasp.GRASP_CENTRE, float)
  tail, head = centre + _ARROW_FROM * axis, centre + _ARROW_TO * axis

  def callback(physics, scene):
    del physics  # Unused.
    if scene.ngeom >= scene.maxgeom:
      return
    scene.ngeom += 1  # `geoms` holds the first ngeom.
    arrow = scene.geoms[scene.ngeom - 1]
    mujoco.mjv_initGeom(arrow, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3),
                        np.eye(3).ravel(), _ARROW_RGBA)
    mujoco.mjv_connector(arrow, mujoco.mjtGeom.mjGEOM_ARROW, 0.004, tail, head)
  return callback


def render(physics, task, camera='close', caption='', height=HEIGHT, width=WIDTH, axis=None):
  """An RGB frame from `camera` with `axis` (default the task's) and `caption` drawn in."""
  axis = np.asarray(task.axis if axis is None else axis, float)
  overlays = (engine.TextOverlay(f'turn about {axis_name(axis)}', caption),)
  return physics.render(height, width, camera_id=camera, overlays=overlays,
                        scene_callback=_draw_axis(axis))
