"""SGS starts mixed with the states a re-orientation hands an axis policy.

In re-orientation (`agents/sequencer.py`) every switch of axis hands the next
policy a grasp in motion, left by the other axis's gait, where its training
started from settled SGS grasps only. `agents/reorient.py --record_takeovers`
records those states; this initializer starts a share of episodes from them and
the rest from SGS, since a policy trained from hand-overs alone forgot its SGS
starts (docs/lab.md).
"""

import pathlib

from dmgait import grasp_bank
from dmgait.initializers import stable_grasp_sampler

# Bump when what a bank of take-overs holds changes.
_VERSION = 1


def bank_key(model):
  """The key of a take-over bank for this compiled model: the model alone, since
  the reorient and gait tasks of an object compile to the same model."""
  return grasp_bank.model_key(model, dict(kind='TakeOvers', version=_VERSION))


class TakeOverStarts(stable_grasp_sampler.StableGraspSampler):
  """Starts from a recorded take-over with probability `fraction`, else from SGS."""

  def __init__(self, hand, obj, axis, takeovers, fraction=0.5, **sgs_options):
    """Initializes the starts.

    Args:
      hand: the `Hand`.
      obj: the `Object`.
      axis: the task's rotation axis in the hand frame.
      takeovers: the bank file of recorded take-over states.
      fraction: the share of episodes that start from a take-over, in [0, 1].
      **sgs_options: `StableGraspSampler`'s options, for the other starts.
    """
    if not 0.0 <= fraction <= 1.0:
      raise ValueError(f'The take-overs\' fraction must be in [0, 1], got {fraction}.')
    super().__init__(hand, obj, axis, **sgs_options)
    self._takeovers_path = pathlib.Path(takeovers)
    self._fraction = float(fraction)
    self._takeovers = None

  @property
  def takeovers(self):
    """The recorded states, a bank as `bank` (loaded at the first reset)."""
    return self._takeovers

  def _make_bank(self, physics, key):
    def missing():
      raise ValueError(
          f'{self._takeovers_path} holds no take-overs recorded for this model of the '
          f'{self._object.shape} (it is missing, unreadable, or from another model); '
          f'record them with: python agents/reorient.py --object {self._object.shape} '
          f'--record_takeovers {self._takeovers_path.parent}')
    self._takeovers = grasp_bank.load_or_build(
        self._takeovers_path, bank_key(physics.model.ptr), missing)
    return super()._make_bank(physics, key)

  def __call__(self, physics, random_state):
    self.ensure_bank(physics)
    bank = self._takeovers if random_state.uniform() < self._fraction else self.bank
    self.restore(physics, random_state.randint(len(bank['qpos'])), bank)
