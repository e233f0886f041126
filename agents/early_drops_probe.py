"""Early drops: the z gait (or its mirror) from reorient_cube's SGS starts, first 3 s."""
import sys
sys.path.insert(0, '/work/main')
from agents import cli  # noqa
from absl import app, flags
import numpy as np, json
from agents import reorient, sequencer
from agents.ppo import loading, collection
from dmgait import suite, grasp
flags.DEFINE_integer('n', 200, '')
flags.DEFINE_integer('steps', 60, '')
flags.DEFINE_string('start', 'none', 'none|hold|lift')
flags.DEFINE_integer('start_steps', 10, '')
flags.DEFINE_integer('rseed', 7000, '')
F = flags.FLAGS

def main(argv):
  runs = dict(z=sequencer.default_run('cube', 'z'), x=sequencer.default_run('cube', 'x'))
  policies, rates, settings = reorient.load_runs(runs)
  env = suite.load('hand', 'reorient_cube', task_kwargs=loading.task_kwargs(settings, 'sgs', targets='uniform', random=F.rseed))
  keys, n_act = collection.observation_keys(env), env.action_spec().shape[0]
  actors = {a: loading.greedy_actor(c, s, keys, n_act) for a, (c, s) in policies.items()}
  actors, rates = sequencer.with_mirrors(actors, rates)
  lift = sequencer.Lift(env.physics, env.task.hand, env.task.action_scale)
  rows = []
  for i in range(F.n):
    ts = env.reset()
    axis = 'z' if i % 2 == 0 else '-z'
    pol = actors[axis]
    pol.observe_first(ts)
    obs = ts.observation
    c0 = int(np.count_nonzero(obs['hand/fingertip_contact_forces']))
    h0 = float(obs['object_position'][2]) - grasp.GRASP_CENTRE[2]
    dropped_at = None
    for t in range(F.steps):
      o = ts.observation
      if F.start == 'hold' and t < F.start_steps:
        a = np.zeros(n_act)
      elif F.start == 'lift' and t < F.start_steps and grasp.GRASP_CENTRE[2] - float(o['object_position'][2]) > 0:
        a = lift.action(o)
      else:
        a = pol.select_action(o)
      ts = env.step(a)
      if env.task.grasp_state.dropped:
        dropped_at = t; break
      if ts.last(): break
    rows.append(dict(axis=axis, c0=c0, h0=h0, drop=dropped_at))
  d = [r for r in rows if r['drop'] is not None]
  print(F.start, F.start_steps, 'drops', len(d), 'of', len(rows), 'at', sorted(r['drop'] for r in d))
  print(' drops c0', [r['c0'] for r in d], 'h0 mm', [round(1000*r['h0'],1) for r in d])
  print(' all c0 hist', np.bincount([r['c0'] for r in rows]), 'h0 mm median', round(1000*np.median([r['h0'] for r in rows]),1))
app.run(main)
