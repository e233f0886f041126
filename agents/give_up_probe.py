"""Probe: once the object has sunk GIVEUP_M below the grasp centre, stop turning and hold (lift back up, then keep the set-points)."""
import os, sys
sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import cli  # noqa
import numpy as np
from agents import sequencer as S
from dmgait import grasp
D = float(os.environ.get('GIVEUP_M', 0.015))
RESUME = float(os.environ.get('RESUME_M', -1))  # resume turning once back above this sink (m); <0 never
orig_select = S.Sequencer.select_action
orig_first = S.Sequencer.observe_first
def observe_first(self, timestep):
  self._gave_up = False
  return orig_first(self, timestep)
def select_action(self, observation):
  sunk = grasp.GRASP_CENTRE[2] - float(np.asarray(observation['object_position'])[2])
  if self._lift is not None and not self._gave_up and sunk > D:
    self._gave_up = True
    self.stalls += 100  # marks give-ups in the summary (stalls // 100)
  if self._gave_up and RESUME >= 0 and sunk <= RESUME:
    self._gave_up = False
  if self._gave_up:
    if sunk > 0:
      return self._lift.action(observation)
    return np.zeros(len(observation['hand/joint_setpoints']))
  return orig_select(self, observation)
S.Sequencer.select_action = select_action
S.Sequencer.observe_first = observe_first
from agents import reorient
from absl import app
app.run(reorient.main)
