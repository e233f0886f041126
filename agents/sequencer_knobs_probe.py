"""agents/reorient.py with sequencer constants patched: KNOB_SET='NAME=VALUE,...'."""
import os, sys
sys.path.insert(0, str(__import__('pathlib').Path(__file__).resolve().parent.parent))
from agents import sequencer
for item in filter(None, os.environ.get('KNOB_SET', '').split(',')):
  name, value = item.split('=')
  setattr(sequencer, name, type(getattr(sequencer, name))(float(value)))
axes = os.environ.get('STALL_AXES')
if axes:
  cls = next(v for v in vars(sequencer).values() if isinstance(v, type) and hasattr(v, '_stalled'))
  orig = cls._stalled
  def _stalled(self):
    return orig(self) and self.axis.lstrip('-') in axes.split('+')
  cls._stalled = _stalled
from agents import reorient
from absl import app
app.run(reorient.main)
