"""The hand can finger-gait: the scripted gait turns round objects past a full turn."""

import numpy as np
import pytest

from dmgait import metrics
from dmgait import scripted_gait


@pytest.mark.parametrize('task_name', ['gait_sphere_z', 'gait_cylinder_z'])
def test_the_scripted_gait_turns_round_objects_a_full_turn_in_an_episode(make_env, task_name):
  env = metrics.PhysicalMetrics(make_env(task_name, init='fixed'))
  policy = scripted_gait.ScriptedGait(env)
  timestep = env.reset()
  touching = [env.task.grasp_state.fingertips_touching.copy()]
  while not timestep.last():
    timestep = env.step(policy(timestep))
    touching.append(env.task.grasp_state.fingertips_touching.copy())
  summary = env.summary()
  assert not summary['dropped']
  assert summary['rotation_rad'] > 2 * np.pi
  # A gait, not in-grasp motion: every fingertip leaves the object and comes back.
  touching = np.array(touching)
  for tip in range(5):
    breaks = np.flatnonzero(touching[:-1, tip] & ~touching[1:, tip])
    assert len(breaks) >= 3, tip
  # ... and touches it again elsewhere: the metric counts those regrasps.
  assert min(summary['regrasps_per_fingertip']) >= 3, summary['regrasps_per_fingertip']
  assert summary['contacts'][:3].sum() == 0  # Always three or more fingertips hold.
  # ... and nothing else, so all of the turn is the fingertips'.
  assert summary['rotation_fingertips_rad'] == pytest.approx(summary['rotation_rad'], rel=0.02)


def test_the_scripted_gait_is_about_z_only(make_env):
  with pytest.raises(ValueError, match='about z'):
    scripted_gait.ScriptedGait(make_env('gait_sphere_x', init='fixed'))


def _held_episodes(env, policy, episodes):
  held = []
  for _ in range(episodes):
    timestep = env.reset()
    while not timestep.last():
      timestep = env.step(policy(timestep))
    held.append(not env.summary()['dropped'])
  return held


def test_the_gait_that_follows_the_object_takes_over_sgs_grasps(make_env):
  # SGS holds the sphere off centre by three to five fingertips, at their own
  # azimuths: the open-loop gait, made for the fixed grasp, drops it.
  env = metrics.PhysicalMetrics(make_env('gait_sphere_z', init='sgs', random=0))
  following = _held_episodes(env, scripted_gait.ScriptedGait(env, recentre=0.5), 4)
  open_loop = _held_episodes(env, scripted_gait.ScriptedGait(env), 12)  # Cheap: they drop.
  assert sum(following) >= 2, following  # 3 of 4 when written (11 of 12 over 12).
  assert sum(open_loop) <= 1, open_loop  # None when written.
