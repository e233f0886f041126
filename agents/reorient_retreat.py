"""Experiment (not kept): Experiment: a policy that loses fingertips soon after it takes over hands back to the one before.

    python agents/reorient_retreat.py lost=3 --object cube --episodes 100 --seed 3000 --sensing object --json
"""
import sys; sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import cli
from absl import app
import numpy as np
from agents import reorient, sequencer as S
args = dict(a.split('=') for a in sys.argv[1:] if '=' in a and not a.startswith('--'))
sys.argv = [a for a in sys.argv if '=' not in a or a.startswith('--')]
WINDOW = int(args.get('window', 80)); LOST = int(args.get('lost', 3)); MAX = int(args.get('max', 2))
class Retreating(S.Sequencer):
  def observe_first(self, timestep):
    super().observe_first(timestep)
    self._from, self._since, self._retreats, self._retreating, self.retreats = None, 0, 0, False, 0
  def select_action(self, observation):
    contacts = int(np.count_nonzero(np.asarray(observation['hand/fingertip_contact_forces'])))
    if (self.turns and self.axis == self.turns[0][0] and self._from not in (None, self.axis)
        and self._since < WINDOW and contacts < LOST and self._retreats < MAX):
      self._retreats += 1; self.retreats += 1; self._retreating = True
      self.axis, self._waited = self._from, 0
      return self._policies[self.axis].select_action(observation)
    before = self.axis
    action = super().select_action(observation)
    if self.axis != before and self.turns and self.axis == self.turns[0][0]:
      if not self._retreating:
        self._retreats = 0
      self._from, self._since, self._retreating = before, 0, False
    else:
      self._since += 1
    return action
S.Sequencer = Retreating
if __name__ == '__main__':
  app.run(reorient.main)
