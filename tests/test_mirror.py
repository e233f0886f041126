"""The hand's mirror symmetry: a mirrored grasp senses and moves as the grasp's mirror image."""

from dm_control import mjcf
import numpy as np
import pytest

from dmgait import mirror
from dmgait import suite


@pytest.mark.parametrize('domain,task_name', suite.ALL_TASKS)
def test_every_observation_has_a_mirror_image_and_twice_is_itself(make_env, domain, task_name):
  del domain  # Unused.
  observation = make_env(task_name).reset().observation
  twice = mirror.observation(mirror.observation(observation))
  assert list(twice) == list(observation)
  for key, value in observation.items():
    np.testing.assert_allclose(twice[key], value, atol=1e-12, err_msg=key)


def test_an_unknown_observable_is_refused():
  with pytest.raises(ValueError, match='object_angular_velocity'):
    mirror.observation({'hand/joint_positions': np.zeros(15), 'object_angular_velocity': 0})


def _mirror_state(physics, hand, obj):
  """The mirror image (y -> -y) of the hand's and the object's state, in place."""
  joints = physics.bind(hand.joints)
  joints.qpos, joints.qvel = mirror.joints(joints.qpos), mirror.joints(joints.qvel)
  hand.set_joint_setpoints(physics, mirror.joints(hand.joint_setpoints(physics)))
  free = physics.bind(mjcf.get_frame_freejoint(obj.mjcf_model))
  # Position and linear velocity: y flips. The quaternion of M R M (M = diag(1, -1, 1))
  # and the angular velocity, an axial vector: x and z flip.
  free.qpos = free.qpos * [1, -1, 1, 1, -1, 1, -1]
  free.qvel = free.qvel * [1, -1, 1, -1, 1, -1]
  physics.forward()


@pytest.mark.parametrize('shape', ['cube', 'sphere'])
def test_a_mirrored_grasp_senses_and_turns_as_the_mirror_image(make_env, shape):
  plain, mirrored = make_env(f'reorient_{shape}'), make_env(f'reorient_{shape}')
  plain.reset(), mirrored.reset()  # The same seed: the same grasp, at rest.
  _mirror_state(mirrored.physics, mirrored.task.hand, mirrored.task.object)
  mirrored.task.set_target(mirrored.physics, mirror.orientation(plain.task.target).reshape(3, 3))
  action = np.random.RandomState(0).uniform(-1.0, 1.0, 15)
  for _ in range(3):
    seen = plain.step(action).observation
    seen_mirrored = mirrored.step(mirror.joints(action)).observation
  expected = mirror.observation(seen)
  assert np.count_nonzero(seen['hand/fingertip_contact_forces']) >= 3  # Still a grasp.
  for key in expected:
    np.testing.assert_allclose(seen_mirrored[key], expected[key], atol=2e-3, err_msg=key)
  # An angular velocity is an axial vector: under y -> -y its x and z flip.
  spin = lambda env: env.physics.data.cvel[env.task.object.body_id][:3]
  np.testing.assert_allclose(spin(mirrored), spin(plain) * [-1.0, 1.0, -1.0], atol=2e-2)
  assert np.abs(spin(plain)).max() > 0.05  # It turned, so the signs are tested.
