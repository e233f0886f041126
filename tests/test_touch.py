"""Touch by its meaning: press an object onto one fingertip and read force, position, normal."""

from dm_control import mjcf
import mujoco
import numpy as np
import pytest

from dmgait import environment
from dmgait import probes


@pytest.fixture
def cube_env(make_env):
  env = make_env('gait_cube_z', init='fixed')
  env.reset()
  return env


@pytest.mark.parametrize('finger,direction,force', [
    (0, (0.0, 0.0, 1.0), 2.0),
    (2, (0.0, 0.0, 1.0), 0.5),
    (3, (0.3, -0.2, 1.0), 1.0),
])
def test_pressed_fingertip_reads_force_position_and_normal(
    cube_env, finger, direction, force):
  tip, radius = probes.press(cube_env, finger, direction, force)
  touch = cube_env.task.hand.touch
  direction = np.asarray(direction) / np.linalg.norm(direction)
  expected_contact = tip.xpos + radius * direction  # The hand frame is the world.
  assert touch.forces[finger] == pytest.approx(force, rel=0.03)
  np.testing.assert_allclose(touch.positions[finger], expected_contact, atol=1e-3)
  assert np.linalg.norm(touch.normals[finger]) == pytest.approx(1.0)
  # The derived normal is MuJoCo's own contact normal, pointing out of the tip.
  data = cube_env.physics.data
  (contact,) = [j for j in range(data.ncon) if tip.element_id in data.contact.geom[j]]
  true_normal = data.contact.frame[contact][:3]
  assert abs(touch.normals[finger] @ true_normal) == pytest.approx(1.0, abs=1e-4)
  assert touch.normals[finger] @ direction > np.cos(0.15)
  others = [i for i in range(5) if i != finger]
  np.testing.assert_array_equal(touch.forces[others], 0.0)
  np.testing.assert_array_equal(touch.positions[others], 0.0)
  np.testing.assert_array_equal(touch.normals[others], 0.0)


def test_observables_are_the_touch_readings(cube_env):
  timestep = cube_env.step(np.zeros(15))  # The fixed grasp: all five touch.
  touch = cube_env.task.hand.touch
  np.testing.assert_array_equal(
      timestep.observation['hand/fingertip_contact_forces'], touch.forces)
  np.testing.assert_array_equal(
      timestep.observation['hand/fingertip_contact_positions'], touch.positions)
  np.testing.assert_array_equal(
      timestep.observation['hand/fingertip_contact_normals'], touch.normals)
  assert (timestep.observation['hand/fingertip_contact_forces'] > 0.1).all()


def test_no_contact_reads_zeros(cube_env):
  physics = cube_env.physics
  start = cube_env.task.object.qpos_address
  physics.data.qpos[start:start + 3] = (0.3, 0.3, 0.3)  # Far from the hand.
  probes.fingers_straight(cube_env)
  physics.forward()
  cube_env.task.hand.after_step(physics, np.random.RandomState(0))
  touch = cube_env.task.hand.touch
  for reading in (touch.forces, touch.positions, touch.normals):
    np.testing.assert_array_equal(reading, 0.0)


def test_position_noise_reaches_the_normal(make_env):
  env = make_env('gait_cube_z', init='fixed', noise={'c': 0.005})
  env.reset()
  tip, radius = probes.press(env, 0, (0.0, 0.0, 1.0), 1.0)
  touch = env.task.hand.touch
  errors = [np.linalg.norm(touch.positions[0] - (tip.xpos + radius * np.array([0, 0, 1.0])))]
  normals = [touch.normals[0].copy()]
  for _ in range(20):
    env.task.hand.after_step(env.physics, env.random_state)
    errors.append(np.linalg.norm(touch.positions[0] - (tip.xpos + [0, 0, radius])))
    normals.append(touch.normals[0].copy())
  assert 0.002 < np.mean(errors) < 0.02  # About sqrt(3) * 5 mm.
  angles = np.arccos(np.clip(np.array(normals) @ [0, 0, 1.0], -1, 1))
  assert np.mean(angles) > 0.1, 'position noise should tilt the derived normal'
  np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)


def test_several_contacts_are_summed_and_force_weighted(make_env):
  """Against MuJoCo's contact list: normal forces summed, positions force-weighted."""
  env = make_env('gait_cube_z')
  timestep, checked = env.reset(), 0
  physics, touch = env.physics, env.task.hand.touch
  tips = [physics.bind(tip).element_id for tip in env.task.hand.fingertips]
  rng = np.random.RandomState(0)
  for _ in range(600):
    timestep = env.step(rng.uniform(-1.0, 1.0, 15))
    if timestep.last():
      timestep = env.reset()
      continue
    physics.forward()  # Contacts and sensors of the current state alike.
    touch.update(physics, None)
    for finger, tip in enumerate(tips):
      contacts = [j for j in range(physics.data.ncon) if tip in physics.data.contact.geom[j]]
      if not 2 <= len(contacts) <= 3:
        continue
      wrench = np.zeros(6)
      forces, positions = [], []
      for j in contacts:
        mujoco.mj_contactForce(physics.model.ptr, physics.data.ptr, j, wrench)
        forces.append(wrench[0])
        positions.append(physics.data.contact.pos[j])
      forces = np.array(forces)
      assert touch.forces[finger] == pytest.approx(forces.sum(), rel=1e-9, abs=1e-12)
      if forces.sum() > 1e-6:  # The hand frame is the world.
        np.testing.assert_allclose(touch.positions[finger],
                                   forces @ np.array(positions) / forces.sum(), atol=1e-9)
      checked += 1
  assert checked >= 5


def test_readings_are_in_the_hand_frame_wherever_the_hand_is(make_env):
  # The hand is a composable entity: attach it elsewhere, turned, and press.
  task = make_env('gait_cube_z', init='fixed').task
  frame = mjcf.get_attachment_frame(task.hand.mjcf_model)
  frame.pos = (0.05, -0.1, 0.3)
  frame.quat = (np.cos(0.3), np.sin(0.3), 0.0, 0.0)  # 0.6 rad about x.
  env = environment.Environment(task, random_state=0)
  env.reset()
  tip, radius = probes.press(env, 1, (0.0, 0.3, 1.0), 1.0)
  palm = env.physics.bind(task.hand.mjcf_model.find('site', 'palm_frame'))
  rotation = palm.xmat.reshape(3, 3)
  assert not np.allclose(rotation, np.eye(3))
  direction = np.array([0.0, 0.3, 1.0]) / np.linalg.norm([0.0, 0.3, 1.0])
  touch = task.hand.touch
  expected_contact = rotation.T @ (tip.xpos + radius * direction - palm.xpos)
  np.testing.assert_allclose(touch.positions[1], expected_contact, atol=1e-3)
  assert touch.normals[1] @ (rotation.T @ direction) > np.cos(0.15)
  assert touch.forces[1] == pytest.approx(1.0, rel=0.03)
  env.close()
