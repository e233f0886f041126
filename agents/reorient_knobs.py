"""Experiment (not kept): Experiment: the sequencer's constants, set from the command line (name=value ...).

    python agents/reorient_knobs.py _PLAN_TOLERANCE=0.3 --object cube --episodes 100 --seed 3000 --sensing object --json
"""
import sys, pathlib; sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import cli
from absl import app
from agents import reorient, sequencer as S
knobs = [a for a in sys.argv[1:] if '=' in a and not a.startswith('--')]
for k in knobs:
  name, value = k.split('='); setattr(S, name, type(getattr(S, name))(value))
sys.argv = [a for a in sys.argv if a not in knobs]
if __name__ == '__main__':
  app.run(reorient.main)
