"""Re-orientation by sequenced axis policies: the plan's geometry and the turns' accounting."""

import json
import math
import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from agents import sequencer as sequencer_module
from agents.ppo import collection
from agents.ppo import loading
from dmgait import geometry
from dmgait import grasp
from dmgait import reorientation
from dmgait import suite
from dmgait import task as task_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The sphere's policies that its re-orientation runs.
SPHERE_Z = os.path.join(ROOT, sequencer_module.pair('sphere', ROOT)['z'])
SPHERE_X = os.path.join(ROOT, sequencer_module.pair('sphere', ROOT)['x'])


def _product(turns):
  rotation = np.eye(3)
  for axis, angle in turns:
    rotation = reorientation.turn_matrix(axis, angle) @ rotation  # About the fixed axes.
  return rotation


@pytest.mark.parametrize('rates', [dict(z=1.0, x=1.0), dict(z=1.0, x=0.2)])
def test_a_plan_makes_the_rotation_with_positive_turns(rates):
  random_state = np.random.RandomState(0)
  for _ in range(300):
    rotation = geometry.random_rotation(random_state)
    turns = reorientation.plan(rotation, rates)
    assert 1 <= len(turns) <= 3
    assert all(0 < angle < 2 * math.pi for _, angle in turns)
    assert all(a != b for (a, _), (b, _) in zip(turns, turns[1:]))  # Neighbours merged.
    np.testing.assert_allclose(_product(turns), rotation, atol=3e-3)


def test_a_plan_is_the_quickest_at_the_rates():
  rotation = reorientation.turn_matrix('x', 1.0) @ reorientation.turn_matrix('z', -0.5)
  turns = reorientation.plan(rotation, dict(z=1.0, x=1.0))
  assert [axis for axis, _ in turns] == ['z', 'x']
  assert [angle for _, angle in turns] == pytest.approx([2 * math.pi - 0.5, 1.0])
  # A slow z policy makes the same rotation with less turning about z.
  turns = reorientation.plan(rotation, dict(z=0.05, x=1.0))
  assert sum(a for axis, a in turns if axis == 'z') < 2 * math.pi - 0.5
  np.testing.assert_allclose(_product(turns), rotation, atol=3e-3)
  # With the z policy alone, only turns about z can be made.
  [(axis, angle)] = reorientation.plan(reorientation.turn_matrix('z', -1.0), dict(z=1.0))
  assert axis == 'z' and angle == pytest.approx(2 * math.pi - 1.0)
  assert reorientation.plan(rotation, dict(z=1.0)) is None


def test_with_mirrored_policies_a_plan_goes_the_shorter_way_round():
  assert reorientation.plan(reorientation.turn_matrix('z', -1.0), {'z': 1.0, '-z': 1.0}) == [
      ('-z', pytest.approx(1.0))]
  rates = {'z': 1.0, 'x': 1.5, '-z': 1.0, '-x': 1.5}
  one_way = dict(z=1.0, x=1.5)
  seconds = lambda turns, r: sum(angle / r[axis] for axis, angle in turns)
  random_state = np.random.RandomState(2)
  for _ in range(300):
    rotation = geometry.random_rotation(random_state)
    turns = reorientation.plan(rotation, rates)
    np.testing.assert_allclose(_product(turns), rotation, atol=3e-3)
    assert all(0 < angle <= math.pi + 1e-9 for _, angle in turns)
    assert seconds(turns, rates) <= seconds(reorientation.plan(rotation, one_way), one_way) + 1e-9


def test_a_plan_may_stop_short_of_the_target_within_its_tolerance():
  rates = dict(z=1.0, x=1.5)
  random_state = np.random.RandomState(1)
  for _ in range(300):
    rotation = geometry.random_rotation(random_state)
    exact = reorientation.plan(rotation, rates)
    near = reorientation.plan(rotation, rates, tolerance=0.2)
    assert reorientation.rotation_angle(rotation @ _product(near).T) <= 0.2 + 1e-9
    seconds = lambda turns: sum(angle / rates[axis] for axis, angle in turns)
    assert seconds(near) <= seconds(exact) + 1e-9
  # Just past the target about z, the exact plan goes almost all the way round.
  past = reorientation.turn_matrix('z', -0.1) @ reorientation.turn_matrix('x', 1.0)
  assert sum(a for _, a in reorientation.plan(past, rates)) > 2 * math.pi - 0.2
  assert reorientation.plan(past, rates, tolerance=0.2) == [('x', pytest.approx(1.0))]
  assert reorientation.plan(reorientation.turn_matrix('z', -0.1), rates, tolerance=0.2) == []


def test_a_plan_starting_off_the_grasps_axis_is_charged_its_extra_seconds():
  rates = {'z': 1.0, 'x': 1.5}
  seconds = lambda turns: sum(angle / rates[axis] for axis, angle in turns)
  random_state = np.random.RandomState(3)
  off_z = 0
  for _ in range(300):
    rotation = geometry.random_rotation(random_state)
    quickest = reorientation.plan(rotation, rates, 0.2)
    about_z = reorientation.plan(rotation, rates, 0.2, 'z', 100.0)
    charged = reorientation.plan(rotation, rates, 0.2, 'z', 3.0)
    # Charged enough, every plan starts about z; any plan still makes the rotation.
    assert about_z[0][0] == 'z'
    for turns in (about_z, charged):
      assert reorientation.rotation_angle(rotation @ _product(turns).T) <= 0.2 + 1e-9
    # A plan starting about x is kept only where starting about z takes 3 s longer.
    if charged[0][0] == 'x':
      assert charged == quickest and seconds(about_z) > seconds(quickest) + 3.0 - 1e-9
    else:
      assert seconds(charged) <= seconds(quickest) + 3.0 + 1e-9
    off_z += quickest[0][0] == 'x' and charged[0][0] == 'z'
  assert off_z > 30  # The charge changes many plans...
  # ...but no charge, or none big enough, leaves a plan as it was.
  quarter_x = reorientation.turn_matrix('x', math.pi / 2)
  assert reorientation.plan(quarter_x, rates, 0.2, 'z', 0.0) == [('x', pytest.approx(math.pi / 2))]
  assert reorientation.plan(quarter_x, rates, 0.2, 'z', 6.0) == [('x', pytest.approx(math.pi / 2))]
  # Mirrored policies start about z either way round.
  mirrored = dict(rates, **{'-z': 1.0, '-x': 1.5})
  assert reorientation.plan(quarter_x, mirrored, 0.2, 'z', 100.0)[0][0] in ('z', '-z')


def _sphere_sequencer(sensing, rate=0.9, seed=2):
  """The sphere's z gait as the z turn, from an SGS grasp it holds.

  (It drops about one start in ten within the first second; this test is of
  the sequencer, so its seed is one of the others.)
  """
  settings, config, saved = loading.load_run(SPHERE_Z)
  env = suite.load('hand', 'reorient_sphere', task_kwargs=loading.task_kwargs(
      settings, targets='z', random=seed))
  actor = loading.greedy_actor(config, saved, collection.observation_keys(env), 15)
  return env, sequencer_module.Sequencer(dict(z=actor), dict(z=rate), sensing)


def _quaternion(matrix):
  quaternion = np.zeros(4)
  mujoco.mju_mat2Quat(quaternion, np.ravel(matrix))
  return quaternion


@pytest.mark.parametrize('sensing', sequencer_module.SENSING)
def test_a_turn_lasts_until_the_object_turned_that_far_or_its_time_passed(sensing):
  env, sequencer = _sphere_sequencer(sensing)
  timestep = env.reset()
  sequencer.observe_first(timestep)
  start = env.task.object_orientation(env.physics)
  # The sequencer plans 1.5 rad about z; the task's own target is off the z
  # axis, so that success cannot end the episode first.
  sequencer.turns = [['z', 1.5]]
  env.task.set_target(env.physics, reorientation.turn_matrix('x', math.pi / 2) @ start)
  steps, turned, before = 0, 0.0, _quaternion(start)
  while not sequencer.turns_made and not timestep.last():
    action = sequencer.select_action(timestep.observation)
    timestep = env.step(action)
    sequencer.observe(action, timestep)
    steps += 1
    # The turn about z as the metrics count it (the integral of w.k), which a
    # tilt on the way does not enter.
    after = _quaternion(env.task.object_orientation(env.physics))
    turned += geometry.turn_about(np.array([0.0, 0.0, 1.0]), before, after)
    before = after
  assert not timestep.last(), 'the sphere was dropped during the turn'
  if sensing == 'object':
    assert turned == pytest.approx(1.5, abs=0.15)
  else:  # Dead reckoning: 1.5 rad at 0.9 rad/s, whatever the object did.
    assert steps == math.ceil(1.5 / 0.9 / task_module.CONTROL_TIMESTEP - 1e-9)
    assert turned > 0.5
  action = sequencer.select_action(timestep.observation)
  if sensing == 'hand':  # Nothing left to turn: the set-points are held.
    np.testing.assert_array_equal(action, np.zeros(15))
  else:  # Plans again, from where the sphere is, towards its own target.
    assert sequencer.turns and sequencer.turns[0][0] == 'z'


def test_a_turn_off_the_policies_axes_is_refused():
  env, sequencer = _sphere_sequencer('object')
  timestep = env.reset()
  observation = dict(timestep.observation, target_orientation=reorientation.turn_matrix(
      'x', 1.0).ravel())
  with pytest.raises(ValueError, match='needs the x-axis policy too'):
    sequencer.observe_first(timestep._replace(observation=observation))
  with pytest.raises(ValueError, match="Unknown sensing 'camera'"):
    sequencer_module.Sequencer(dict(z=None), dict(z=1.0), 'camera')
  with pytest.raises(ValueError, match=r"regrasp_axes are of z and x, got \['y'\]"):
    sequencer_module.Sequencer(dict(z=None), dict(z=1.0), regrasp_axes=('y',))


def _reorient(*args):
  return subprocess.run([sys.executable, os.path.join(ROOT, 'agents', 'reorient.py'), *args],
                        capture_output=True, text=True, cwd=ROOT,
                        env=dict(os.environ, PYTHONWARNINGS='ignore'))


def test_reorient_takes_the_objects_own_options_unless_told():
  """The cube re-orients mirrored with lifts, regrasping only a stalled pivot, by default;
  a flag changes each."""
  cube = sequencer_module.pair('cube', ROOT)
  assert (cube['mirrored'], cube['lift'], cube['regrasp_axes']) == (True, True, ('x',))
  sphere = sequencer_module.pair('sphere', ROOT)
  assert (sphere['mirrored'], sphere['lift'], sphere['regrasp_axes']) == (False, False,
                                                                          ('z', 'x'))
  for flags, mirrored, lift, regrasp_axes in (((), True, True, ['x']),
                                              (('--nolift', '--regrasp_axes=z,x'), True, False,
                                               ['z', 'x'])):
    result = _reorient('--object', 'cube', '--targets', 'z', '--init', 'fixed', '--episodes',
                       '1', '--sensing', 'object', '--json', *flags)
    assert result.returncode == 0, result.stderr[-3000:]
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert (report['mirrored'], report['lift'], report['regrasp_axes']) == (
        mirrored, lift, regrasp_axes)
    assert report['runs'] == dict(z=cube['z'])
    assert set(report['rates_rad_per_s']) == {'z', '-z'}  # The gait and its mirror image.
    assert bool(report['sensing']['object']['episodes_detail'][0]['lift_steps']) <= lift


def test_a_pair_that_names_anything_else_is_refused(tmp_path):
  (tmp_path / 'runs' / 'reorient' / 'cube').mkdir(parents=True)
  path = tmp_path / 'runs' / 'reorient' / 'cube' / 'pair.json'
  with pytest.raises(ValueError, match='must name runs z and x'):
    path.write_text(json.dumps(dict(z='runs/gait_cube_z', mirror=True)))
    sequencer_module.pair('cube', tmp_path)
  with pytest.raises(ValueError, match='not a re-orientation pair'):
    sequencer_module.pair('sphere', tmp_path)


def test_reorient_reports_each_sensing_on_turns_about_z():
  result = _reorient('--object', 'sphere', '--targets', 'z', '--init', 'fixed', '--episodes',
                     '2', '--json')
  assert result.returncode == 0, result.stderr[-3000:]
  report = json.loads(result.stdout.strip().splitlines()[-1])
  assert set(report['sensing']) == set(sequencer_module.SENSING)
  assert report['runs'] == dict(z=sequencer_module.pair('sphere', ROOT)['z'])
  assert not report['mirrored'] and not report['lift']  # The sphere's own options.
  evaluation = json.load(open(os.path.join(ROOT, report['runs']['z'], 'evaluation.json')))
  assert report['rates_rad_per_s']['z'] == pytest.approx(
      evaluation['rotation_rad_median'] / task_module.TIME_LIMIT)
  for sensing in report['sensing'].values():
    for episode in sensing['episodes_detail']:
      assert episode['success'] == (episode['final_error_rad'] <= reorientation.TOLERANCE
                                    and not episode['dropped'])
      assert [axis for axis, _ in episode['planned_turns']] == ['z']
      # Only the z policy acted, and no longer than the episode.
      assert set(episode['acting_seconds']) <= {'z'} and episode['last_axis'] in (None, 'z')
      assert sum(episode['acting_seconds'].values()) <= episode['seconds'] + 1e-6
      assert 0.0 <= episode['seconds_since_take_over'] <= episode['seconds']
    assert set(sensing['drops_by_axis']) == {'z'}
    assert sum(sensing['drops_by_axis'].values()) == sum(
        e['dropped'] for e in sensing['episodes_detail'])


def test_reorient_counts_consecutive_goals_within_a_tighter_tolerance_settled():
  """Dactyl's count at DeXtreme's 0.1 rad, with Visual Dexterity's settled object."""
  result = _reorient('--object', 'sphere', '--targets', 'z', '--init', 'fixed', '--episodes',
                     '1', '--sensing', 'object', '--consecutive', '--tolerance', '0.1',
                     '--settled_speed', '0.5', '--json')
  assert result.returncode == 0, result.stderr[-3000:]
  report = json.loads(result.stdout.strip().splitlines()[-1])
  assert (report['tolerance'], report['settled_speed'], report['consecutive']) == (0.1, 0.5, True)
  sensing = report['sensing']['object']
  (episode,) = sensing['episodes_detail']
  assert sensing['consecutive_successes_median'] == episode['successes'] == len(
      episode['goal_seconds'])
  assert sum(episode['goal_seconds']) <= episode['seconds'] + 1e-6
  assert all(0 < s <= reorientation.GOAL_TIME_LIMIT for s in episode['goal_seconds'])
  # It ended by a drop, a goal's timeout or the most goals, not the 60 s of a single goal.
  assert (episode['dropped'] or episode['successes'] == reorientation.MAX_SUCCESSES
          or episode['seconds'] - sum(episode['goal_seconds']) >= reorientation.GOAL_TIME_LIMIT
          - 1e-6)


def test_reorient_refuses_regrasps_about_an_axis_it_has_no_policy_for():
  result = _reorient('--object', 'sphere', '--regrasp_axes', 'x,y')
  assert result.returncode == 2
  assert "--regrasp_axes takes z and x, or nothing for no regrasps; got ['x', 'y']" in result.stderr
  assert 'Traceback' not in result.stderr


def test_reorient_without_the_x_policy_says_what_to_train(tmp_path):
  result = _reorient('--object', 'sphere', '--x_run', str(tmp_path / 'gait_sphere_x'))
  assert result.returncode == 2
  assert 'no run directory' in result.stderr and 'train the axis policies first' in result.stderr
  assert 'Traceback' not in result.stderr


def _both_sphere_policies(seed, sensing):
  """reorient_sphere reset with `seed`, the sphere's z and x policies, and a sequencer of them."""
  settings, config, saved = loading.load_run(SPHERE_Z)
  env = suite.load('hand', 'reorient_sphere', task_kwargs=loading.task_kwargs(
      settings, random=seed))
  keys = collection.observation_keys(env)
  actors = dict(z=loading.greedy_actor(config, saved, keys, 15),
                x=loading.greedy_actor(*loading.load_run(SPHERE_X)[1:], keys, 15))
  sequencer = sequencer_module.Sequencer(actors, dict(z=1.0, x=1.5), sensing)
  timestep = env.reset()
  sequencer.observe_first(timestep)
  return env, actors, sequencer, timestep


def test_only_the_first_plan_is_charged_for_starting_off_the_grasps_axis():
  env, _, sequencer, timestep = _both_sphere_policies(5, 'object')
  rates, tolerance = dict(z=1.0, x=1.5), reorientation.TOLERANCE / 2
  random_state = np.random.RandomState(0)
  rotation = geometry.random_rotation(random_state)
  while reorientation.plan(rotation, rates, tolerance)[0][0] != 'x' or reorientation.plan(
      rotation, rates, tolerance, 'z', sequencer_module.FIRST_CHARGE)[0][0] != 'z':
    rotation = geometry.random_rotation(random_state)
  start = env.task.object_orientation(env.physics)
  env.task.set_target(env.physics, rotation @ start)
  sequencer.observe_first(timestep._replace(observation=dict(
      timestep.observation, target_orientation=env.task.target.ravel())))
  assert sequencer_module.FIRST_AXIS == 'z'
  assert sequencer.planned_turns[0][0] == 'z'  # From the SGS grasp about z: about z first.
  # Replanning mid-episode, from the same orientation: the quickest, about x first.
  sequencer._plan(start, env.task.target, replan=True)  # pylint: disable=protected-access
  quickest = reorientation.plan(rotation, rates, tolerance)
  assert [axis for axis, _ in sequencer.turns] == [axis for axis, _ in quickest]
  assert [angle for _, angle in sequencer.turns] == pytest.approx([a for _, a in quickest])
  assert sequencer.turns[0][0] == 'x'


@pytest.mark.parametrize('firm', [4, 6])
def test_a_switch_of_axis_waits_for_four_fingertips_for_a_second_at_most(firm, monkeypatch):
  # With six fingertips asked of a five-finger hand, every wait lasts the second.
  monkeypatch.setattr(sequencer_module, '_FIRM_CONTACTS', firm)
  # Dead reckoning, so that the plan below is kept whatever the sphere does.
  env, _, sequencer, timestep = _both_sphere_policies(5, 'hand')
  sequencer.turns = [['z', 0.5], ['x', 0.5], ['z', 0.5], ['x', 0.5]]
  waited, switches, waits_ended = 0, 0, set()
  while sequencer.turns_made < 4 and not timestep.last():
    contacts = np.count_nonzero(timestep.observation['hand/fingertip_contact_forces'])
    acting = sequencer.axis
    action = sequencer.select_action(timestep.observation)
    if acting is not None and sequencer.turns[0][0] != acting:  # A switch is due.
      if sequencer.axis == acting:  # It waits, and the acting policy goes on.
        assert contacts < firm
        waited += 1
        assert waited <= 20
      else:
        assert contacts >= firm or waited == 20
        waits_ended.add('firm grasp' if contacts >= firm else 'a second')
        switches, waited = switches + 1, 0
    timestep = env.step(action)
    sequencer.observe(action, timestep)
  assert switches == 3, 'the sphere was dropped'
  if firm == 4:
    assert sequencer.waits > 0 and waits_ended == {'firm grasp'}
  else:  # Each of the three switches waited its whole second.
    assert sequencer.waits == 20 * switches and waits_ended == {'a second'}


def test_a_take_over_blends_the_two_policies_actions_for_its_first_steps():
  env, actors, sequencer, timestep = _both_sphere_policies(3, 'hand')
  sequencer.turns = [['z', 0.2], ['x', 1.0]]
  since_take_over = None
  while since_take_over is None or since_take_over <= sequencer_module.BLEND_STEPS + 2:
    before = sequencer.axis
    action = sequencer.select_action(timestep.observation)
    own = actors[sequencer.axis].select_action(timestep.observation)
    if before == 'z' and sequencer.axis == 'x':
      since_take_over = 0
    if since_take_over is None:  # The z policy alone, before.
      np.testing.assert_allclose(action, own)
    else:
      since_take_over += 1
      share = min(since_take_over / (sequencer_module.BLEND_STEPS + 1), 1.0)
      np.testing.assert_allclose(
          action, share * own + (1 - share) * actors['z'].select_action(timestep.observation),
          atol=1e-6)
      # The blend leaves the x policy alone after BLEND_STEPS steps, and differs before.
      assert (share == 1.0) == np.allclose(action, own, atol=1e-6)
    timestep = env.step(action)
    sequencer.observe(action, timestep)
    assert not timestep.last()


@pytest.mark.parametrize('regrasp_axes', [('z', 'x'), ('x',)])
def test_a_stalled_turn_is_handed_to_the_other_axis_to_regrasp(regrasp_axes):
  """...where its axis is one of `regrasp_axes`; otherwise it goes on."""
  env, actors, _, timestep = _both_sphere_policies(2, 'object')
  sequencer = sequencer_module.Sequencer(actors, dict(z=1.0, x=1.5), 'object',
                                         regrasp_axes=regrasp_axes)
  sequencer.observe_first(timestep)
  sequencer.turns = [['z', 20.0]]

  def step(frozen=None):
    action = sequencer.select_action(timestep.observation)
    after = env.step(action)
    assert not after.last(), 'the sphere was dropped'
    seen = after if frozen is None else after._replace(
        observation=dict(after.observation, object_orientation=frozen))
    sequencer.observe(action, seen)
    return after

  # Turning, the sphere's gait gains far more than the stall's 0.2 rad in 2 s.
  for _ in range(2 * sequencer_module.STALL_STEPS):
    timestep = step()
  assert sequencer.stalls == 0 and [axis for axis, _ in sequencer.turns] == ['z']
  assert sequencer.turns[0][1] < 20.0 - 2 * 0.2
  # The camera sees it stop: 2 s later the x policy first turns 1 rad, to regrasp.
  frozen = timestep.observation['object_orientation']
  for _ in range(sequencer_module.STALL_STEPS):
    assert sequencer.stalls == 0
    timestep = step(frozen)
  if 'z' in regrasp_axes:
    assert sequencer.stalls == 1
    assert sequencer.turns[0] == ['x', sequencer_module.NUDGE_RAD]
    assert sequencer.turns[1][0] == 'z'
  else:  # The stalled gait goes on.
    assert sequencer.stalls == 0 and [axis for axis, _ in sequencer.turns] == ['z']


def test_a_mirrored_policy_makes_a_turn_about_minus_z():
  # (The sphere's gait tilts it off z on some starts, which turns about z
  # alone cannot undo; seed 1's start is not one of them.)
  env, sequencer = _sphere_sequencer('object', seed=1)
  z = sequencer._policies['z']  # pylint: disable=protected-access
  policies, rates = sequencer_module.with_mirrors(dict(z=z), dict(z=0.9))
  assert isinstance(policies['-z'], sequencer_module.Mirrored) and rates['-z'] == 0.9
  sequencer = sequencer_module.Sequencer(policies, rates, 'object')
  timestep = env.reset()
  start = env.task.object_orientation(env.physics)
  env.task.set_target(env.physics, reorientation.turn_matrix('z', -1.5) @ start)
  timestep = timestep._replace(observation=dict(
      timestep.observation, target_orientation=env.task.target.ravel()))
  sequencer.observe_first(timestep)
  assert [axis for axis, _ in sequencer.planned_turns] == ['-z']  # Not 4.8 rad about +z.
  turned, before = 0.0, _quaternion(start)
  while not timestep.last():
    action = sequencer.select_action(timestep.observation)
    timestep = env.step(action)
    sequencer.observe(action, timestep)
    after = _quaternion(env.task.object_orientation(env.physics))
    turned += geometry.turn_about(np.array([0.0, 0.0, 1.0]), before, after)
    before = after
  assert env.task.succeeded, 'the sphere was dropped or the turn not made'
  assert -1.5 - 0.4 < turned < -1.5 + 0.4


def test_a_lift_carries_a_held_cube_up():
  env = suite.load('hand', 'reorient_cube', task_kwargs=dict(random=0))
  timestep = env.reset()
  lift = sequencer_module.Lift(env.physics, env.task.hand, env.task.action_scale)
  start = timestep.observation['object_position'].copy()
  touching = np.asarray(timestep.observation['hand/fingertip_contact_forces']) > 0
  action = lift.action(timestep.observation).reshape(5, 3)
  assert np.abs(action[touching]).max() > 0.1 and not action[~touching].any()
  for _ in range(10):
    timestep = env.step(lift.action(timestep.observation))
    assert not timestep.last(), 'the cube was dropped'
  rise = timestep.observation['object_position'] - start
  # 2 mm a step commanded: the cube goes up with the fingertips, not sideways.
  assert rise[2] > 0.008 and np.linalg.norm(rise[:2]) < rise[2]
  assert env.task.grasp_state.held_by_fingertips


def test_a_sunk_object_is_lifted_before_a_switch_of_axis():
  settings, config, saved = loading.load_run(os.path.join(ROOT, 'runs', 'gait_cube_z'))
  env = suite.load('hand', 'reorient_cube', task_kwargs=loading.task_kwargs(settings, random=0))
  keys = collection.observation_keys(env)
  actors = dict(z=loading.greedy_actor(config, saved, keys, 15), x=loading.greedy_actor(
      *loading.load_run(os.path.join(ROOT, 'runs', 'gait_cube_x'))[1:], keys, 15))
  lift = sequencer_module.Lift(env.physics, env.task.hand, env.task.action_scale)
  with pytest.raises(ValueError, match="needs sensing 'object'"):
    sequencer_module.Sequencer(actors, dict(z=1.0, x=1.0), 'hand', lift=lift)
  sequencer = sequencer_module.Sequencer(actors, dict(z=1.0, x=1.0), 'object', lift=lift)
  timestep = env.reset()
  env.task.set_target(env.physics, reorientation.turn_matrix('x', 1.0)
                      @ env.task.object_orientation(env.physics))
  timestep = timestep._replace(observation=dict(
      timestep.observation, target_orientation=env.task.target.ravel()))
  sequencer.observe_first(timestep)
  assert [axis for axis, _ in sequencer.turns] == ['x']
  sequencer.axis = 'z'  # As if the z policy had made a turn before: a switch is due.
  height = lambda: float(timestep.observation['object_position'][2])
  start = height()
  assert grasp.GRASP_CENTRE[2] - start > sequencer_module.SUNK  # This SGS grasp holds it low.
  for _ in range(sequencer_module.MAX_LIFT_STEPS + 20):
    lifts = sequencer.lifts
    action = sequencer.select_action(timestep.observation)
    if sequencer.axis == 'x':
      break
    if sequencer.lifts > lifts:  # Lifting, until the cube is back at the grasp centre.
      assert height() < grasp.GRASP_CENTRE[2]
      np.testing.assert_allclose(action, lift.action(timestep.observation))
    timestep = env.step(action)
    sequencer.observe(action, timestep)
    assert not timestep.last(), 'the cube was dropped'
  assert sequencer.axis == 'x' and 0 < sequencer.lifts <= sequencer_module.MAX_LIFT_STEPS
  # The x policy took over a cube carried back up, not the sunk one.
  assert height() > start + sequencer_module.SUNK
