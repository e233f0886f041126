"""Experiment (not kept): replan every step; switch axis only when the best plan starts on the other one, after --min_turn of the current turn.

    python agents/reorient_receding.py --object cube --episodes 50 --min_turn 1.0
"""
import sys
sys.path.insert(0, '/work/main')
from agents import cli
from absl import app, flags
import numpy as np
from agents import reorient, sequencer as S
from agents.ppo import loading, collection
from dmgait import suite, reorientation
flags.DEFINE_float('min_turn', 0.3, 'rad a turn makes before the axis may change')
class Receding(S.Sequencer):
  def observe_first(self, timestep):
    super().observe_first(timestep); self._made = 0.0
  def observe(self, action, next_timestep):
    orientation = S._matrix(next_timestep.observation, 'object_orientation')
    if self.turns and self.axis == self.turns[0][0]:
      step = reorientation.rotation_vector(orientation @ self._orientation.T)
      self._made += float(step @ S.AXES[self.axis])
    current = self.axis
    try:
      self._plan(orientation, self._target, replan=True)
    except ValueError:
      pass
    if self.turns and current and self.turns[0][0] != current and self._made < flags.FLAGS.min_turn:
      self.turns.insert(0, [current, flags.FLAGS.min_turn - self._made])
    if self.turns and self.turns[0][0] != current:
      self._made = 0.0; self.turns_made += 1
    self._orientation = orientation
def main(_):
  shape = flags.FLAGS.object
  runs = dict(z=f'runs/gait_{shape}_z', x=f'runs/gait_{shape}_x')
  policies, rates, settings = reorient.load_runs(runs)
  env = suite.load('hand', f'reorient_{shape}', task_kwargs=loading.task_kwargs(settings, 'sgs', targets='uniform', random=flags.FLAGS.seed))
  keys, n = collection.observation_keys(env), env.action_spec().shape[0]
  actors = {a: loading.greedy_actor(c, s, keys, n) for a, (c, s) in policies.items()}
  seq = Receding(actors, rates, 'object')
  eps = [reorient.episode(env, seq) for _ in range(flags.FLAGS.episodes)]
  r = reorient.report(eps)
  print(shape, flags.FLAGS.min_turn, r['success_rate'], r['drop_rate'], r['drops_by_axis'], np.mean([e['turns_made'] for e in eps]), r['seconds_to_success_median'])
if __name__ == '__main__':
  app.run(main)
