"""Grasps recorded from a running policy: the states that another policy hands over.

Re-orientation runs one axis policy after another, and each takes over the grasp
the one before left, in motion, rather than a settled SGS grasp.
`agents/record_handovers.py` records such states from a trained policy into a
bank file; this initializer resets to them, so that a policy can train from the
states it will be handed.
"""

import pathlib

from dmgait import grasp_bank
from dmgait.initializers import settled_grasps

# Bump when what a recorded bank holds changes.
_VERSION = 1
_PARAMS = dict(kind='RecordedGrasps', version=_VERSION)


def bank_key(model):
  """The key a recorded bank for this compiled model holds: the model alone, so
  that a bank recorded in one task of a model serves every task of it."""
  return grasp_bank.model_key(model, _PARAMS)


class RecordedGrasps(settled_grasps.SettledGrasps):
  """Resets to the states of a recorded bank file (qpos, qvel, ctrl per state)."""

  def __init__(self, hand, obj, axis, path):
    super().__init__(hand, obj, axis, settle_time=0.0)
    self._path = pathlib.Path(path)

  def _params(self):
    return _PARAMS

  def _make_bank(self, physics, key):
    def missing():
      raise ValueError(
          f'{self._path} holds no grasps recorded for this model of the {self._object.shape} '
          '(it is missing, unreadable, or recorded with another model); record them with: '
          f'python agents/record_handovers.py --object {self._object.shape} --out {self._path}')
    return grasp_bank.load_or_build(self._path, key, missing)
