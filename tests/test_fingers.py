"""The finger-shared policy: the hand's five-fold symmetry, built into its inputs and MLP."""

import jax
import numpy as np
import pytest

from agents.ppo import collection
from agents.ppo import networks
from dmgait import suite
from dmgait.policies import inputs
from dmgait.policies import numpy_networks

KEYS = ('hand/fingertip_contact_forces', 'hand/fingertip_contact_normals',
        'hand/fingertip_contact_positions', 'hand/joint_positions', 'hand/joint_setpoints')


def _turned(observation):
  """The observation of the hand turned by one finger: finger i's state is finger i+1's."""
  step = inputs.AZIMUTHS[1]
  turn = np.array([[np.cos(step), -np.sin(step), 0], [np.sin(step), np.cos(step), 0],
                   [0, 0, 1]])
  turned = {}
  for key, value in observation.items():
    block = np.roll(np.asarray(value).reshape(inputs.NUM_FINGERS, -1), 1, axis=0)
    if key in inputs.VECTOR_KEYS:
      block = block @ turn.T
    turned[key] = block.reshape(np.shape(value))
  return turned


def test_the_azimuths_are_the_hands():
  env = suite.load('hand', 'gait_sphere_z')
  np.testing.assert_allclose(np.exp(1j * env.task.hand.finger_azimuths),
                             np.exp(1j * inputs.AZIMUTHS), atol=1e-4)  # xml/hand.xml: 5 digits.
  assert collection.observation_keys(env) == KEYS


def test_every_finger_sees_the_fixed_grasp_alike():
  # The fixed grasp presses the five fingertips on the sphere alike, so in
  # each finger's own frame the five rows of observations are nearly the same.
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=dict(init='fixed'))
  observation = env.reset().observation
  assert all(np.asarray(observation['hand/fingertip_contact_forces']) > 0)
  rows = inputs.finger_rows(observation, KEYS)
  assert rows.shape == (5, 13)
  spread = np.abs(rows - rows.mean(axis=0)).max(axis=0)
  normals, positions = spread[1:4], spread[4:7]
  assert normals.max() < 0.01 and positions.max() < 0.001, spread
  assert spread[7:].max() < 0.01, spread  # q and q_d (rad).
  # In the hand frame the same vectors point five ways.
  hand_positions = np.asarray(observation['hand/fingertip_contact_positions']).reshape(5, 3)
  assert np.abs(hand_positions - hand_positions.mean(axis=0)).max() > 0.03


def _policies(finger_shared, finger_index, observation):
  """A policy with a head moved away from its near-zero start, in haiku and in numpy."""
  nets = networks.make_networks(15, (32, 32), -1.0, finger_shared=finger_shared,
                                finger_index=finger_index)
  params = nets.init(jax.random.PRNGKey(3), inputs.flatten(observation, KEYS, finger_shared))
  params = jax.tree.map(lambda p: p + 0.1 * np.random.RandomState(4).normal(size=p.shape),
                        params)
  fast = numpy_networks.NumpyPolicy(params, finger_shared, finger_index)
  assert fast.input_size == 65
  return nets, params, fast


@pytest.mark.parametrize('finger_shared,finger_index', [(True, False), (False, False),
                                                        (True, True)])
def test_a_turned_hand_gets_the_turned_action_only_from_the_symmetric_policy(
    finger_shared, finger_index):
  rng = np.random.RandomState(0)
  observation = {key: rng.normal(size=n) for key, n in zip(KEYS, (5, 15, 15, 15, 15))}
  nets, params, fast = _policies(finger_shared, finger_index, observation)
  flat = inputs.flatten(observation, KEYS, finger_shared)
  turned = inputs.flatten(_turned(observation), KEYS, finger_shared)
  means = [np.asarray(nets.apply(params, x)[0].loc) for x in (flat, turned)]
  for x, mean in zip((flat, turned), means):  # numpy and haiku agree.
    np.testing.assert_allclose(fast.mean(x), mean, rtol=1e-4, atol=1e-5)
  # A batch, as the learner applies it, gives each sample its own fingers' actions.
  batched = np.asarray(nets.apply(params, np.stack([flat, turned]))[0].loc)
  np.testing.assert_allclose(batched, np.stack(means), rtol=1e-5, atol=1e-6)
  finger_moved = np.roll(means[0].reshape(5, 3), 1, axis=0).ravel()
  symmetric = finger_shared and not finger_index
  assert np.allclose(means[1], finger_moved, atol=1e-5) == symmetric
  if finger_shared:  # One log std per joint of a finger, the same for every finger.
    assert params['~']['log_std'].shape == (3,)
    np.testing.assert_allclose(fast.std.reshape(5, 3), np.exp(params['~']['log_std'])[None]
                               * np.ones((5, 1)), rtol=1e-6)


@pytest.mark.parametrize('finger_index', [False, True])
def test_only_fingers_that_know_their_index_move_differently_in_a_symmetric_grasp(
    finger_index):
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=dict(init='fixed'))
  observation = {k: v for k, v in env.reset().observation.items() if k in KEYS}
  _, _, fast = _policies(True, finger_index, observation)
  actions = fast.mean(inputs.flatten(observation, KEYS, True)).reshape(5, 3)
  differ = np.abs(actions - actions.mean(axis=0)).max()
  assert (differ > 1e-3) == finger_index, differ


@pytest.mark.parametrize('domain_name,task_name', suite.ALL_TASKS)
def test_the_policy_is_shared_by_default_exactly_where_the_symmetry_holds(domain_name,
                                                                         task_name):
  env = suite.load(domain_name, task_name, task_kwargs=dict(init='fixed'))
  axis = env.task.axis
  # A re-orientation starts from grasps about z and its policies are the gaits'.
  z_axis = task_name.endswith('_z') or task_name.startswith('reorient_')
  assert inputs.finger_shared_for(None, axis, task_name) == z_axis
  assert inputs.finger_shared_for(False, axis, task_name) is False
  if z_axis:
    assert inputs.finger_shared_for(True, axis, task_name) is True
  else:
    with pytest.raises(ValueError, match=f'needs a z-axis task.*{task_name}'):
      inputs.finger_shared_for(True, axis, task_name)


@pytest.mark.parametrize('finger_shared', [False, True])
def test_the_actors_flattener_is_flatten(finger_shared):
  env = suite.load('hand', 'gait_sphere_z', task_kwargs=dict(random=1))
  flattener = inputs.Flattener(KEYS, finger_shared)
  timestep = env.reset()
  for _ in range(5):  # States with and without contacts, after the first one built it.
    flat = flattener(timestep.observation)
    np.testing.assert_allclose(flat, inputs.flatten(timestep.observation, KEYS, finger_shared),
                               rtol=1e-12, atol=1e-15)
    timestep = env.step(np.full(15, 0.8))
  assert np.any(np.asarray(timestep.observation['hand/fingertip_contact_positions']))
