"""Probe: each take-over picks, among several runs of its axis, the one whose critic values the grasp most.

Flags as agents/reorient.py plus --z_runs, --x_runs (comma lists)."""
import sys
sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import cli  # noqa
from absl import app, flags
import numpy as np
from acme import core
from agents import reorient as R
from agents import sequencer as S
from agents.ppo import loading

_ZR = flags.DEFINE_list('z_runs', [], '')
_XR = flags.DEFINE_list('x_runs', [], '')
_PICK = flags.DEFINE_string('pick', 'value', 'value | first')
STEP = [0]


class Selector(core.Actor):
  def __init__(self, actors):
    self._actors, self._current, self._last = actors, 0, -5
    self.picks = np.zeros(len(actors), int)

  def select_action(self, observation):
    if self._last < STEP[0] - 1:
      if _PICK.value == 'value':
        vals = [a._policy.value(a._normalized(observation)) for a in self._actors]
        self._current = int(np.argmax(vals))
      self.picks[self._current] += 1
    self._last = STEP[0]
    return self._actors[self._current].select_action(observation)

  def observe_first(self, timestep):
    self._last = -5
    for a in self._actors: a.observe_first(timestep)

  def observe(self, action, next_timestep):
    for a in self._actors: a.observe(action, next_timestep)

  def update(self, wait=False):
    pass

orig_select = S.Sequencer.select_action
def select_action(self, observation):
  STEP[0] += 1
  return orig_select(self, observation)
S.Sequencer.select_action = select_action

orig_greedy = loading.greedy_actor
SELECTORS = []
def greedy_actor(config, saved, keys, n):
  if isinstance(saved, list):
    sel = Selector([orig_greedy(c, s, keys, n) for c, s in saved])
    SELECTORS.append(sel)
    return sel
  return orig_greedy(config, saved, keys, n)
loading.greedy_actor = greedy_actor

import copy
orig_mirrors = S.with_mirrors
def with_mirrors(policies, rates):
  out, rates = orig_mirrors(policies, rates)
  for axis, actor in list(out.items()):
    if isinstance(actor, S.Mirrored) and isinstance(actor._policy, Selector):
      twin = copy.copy(actor._policy); twin.picks = np.zeros_like(twin.picks)
      SELECTORS.append(twin)
      out[axis] = S.Mirrored(twin)
  return out, rates
S.with_mirrors = with_mirrors
R.sequencer_module.with_mirrors = with_mirrors

orig_load = R.load_runs
def load_runs(runs):
  policies, rates, settings = orig_load(runs)
  for axis, extra in (('z', _ZR.value), ('x', _XR.value)):
    if extra:
      more = [orig_load({'z': r})[0]['z'] for r in extra]
      policies[axis] = (policies[axis][0], [policies[axis]] + more)
  return policies, rates, settings
R.load_runs = load_runs

def main(argv):
  R.main(argv)
  for s in SELECTORS: print('picks', s.picks.tolist(), file=sys.stderr)

if __name__ == '__main__':
  app.run(main)
