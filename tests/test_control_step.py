"""The C of a control step refuses arrays it cannot read, saying which and why."""

import numpy as np
import pytest

from dmgait import _control_step


def _touch_args(**changes):
  args = dict(sensordata=np.zeros(100), start=0, num_tips=5, dim=7, frame=None,
              position_noise=None, force_noise=None, positions=np.empty((5, 3)),
              forces=np.empty(5), normals=np.empty((5, 3)))
  args.update(changes)
  return list(args.values())


def test_touch_reads_zeros_where_nothing_is_found():
  args = _touch_args()
  args[-3][:], args[-2][:], args[-1][:] = 1.0, 1.0, 1.0
  _control_step.touch(*args)
  for out in args[-3:]:
    np.testing.assert_array_equal(out, 0.0)


@pytest.mark.parametrize('changes,message', [
    (dict(positions=np.empty((5, 3), np.float32)), "positions must be an array of 15 items of format 'd'"),
    (dict(forces=np.empty(4)), 'forces must be an array of 5 items'),
    (dict(normals=np.empty(15)[::-1]), 'contiguous'),
    (dict(sensordata=np.zeros(40)), 'sensordata must be an array of at least 50 items'),
    (dict(frame=np.zeros(9)), 'frame must be an array of 12 items'),
    (dict(force_noise=np.zeros(3)), 'force_noise must be an array of 5 items'),
    (dict(dim=8), 'dim must be a positive multiple of 7'),
    (dict(start=-1), 'must not be negative'),
])
def test_touch_refuses_bad_arrays(changes, message):
  with pytest.raises((ValueError, BufferError), match=message):
    _control_step.touch(*_touch_args(**changes))


def test_readonly_outputs_are_refused():
  forces = np.empty(5)
  forces.flags.writeable = False
  with pytest.raises((ValueError, BufferError), match='not writable|read-only'):
    _control_step.touch(*_touch_args(forces=forces))


def test_move_setpoints_writes_nothing_for_a_non_finite_action():
  ctrl = np.zeros(17)
  action = np.r_[np.ones(14), np.nan]
  assert not _control_step.move_setpoints(action, ctrl, 2, np.full(15, -1.0), np.ones(15), 0.1)
  np.testing.assert_array_equal(ctrl, 0.0)
  assert _control_step.move_setpoints(np.ones(15), ctrl, 2, np.full(15, -1.0), np.ones(15), 0.1)
  np.testing.assert_allclose(ctrl, np.r_[0.0, 0.0, np.full(15, 0.1)])


@pytest.mark.parametrize('args,error,message', [
    ((np.ones(14), np.zeros(17), 2, np.zeros(15), np.ones(15), 0.1), ValueError,
     'action must be an array of 15 items'),
    ((np.ones(15), np.zeros(16), 2, np.zeros(15), np.ones(15), 0.1), ValueError,
     'ctrl must be an array of at least 17 items'),
    ((np.ones(15), np.zeros(17), 2, np.zeros(15), np.ones(15)), TypeError,
     'move_setpoints takes 6 arguments; got 5'),
])
def test_move_setpoints_refuses_bad_arguments(args, error, message):
  with pytest.raises(error, match=message):
    _control_step.move_setpoints(*args)


def test_grasp_refuses_a_short_reading():
  with pytest.raises(ValueError, match='sensordata must be an array of at least 14 items'):
    _control_step.grasp(np.zeros(13), 0, 5, 0.0, 0.0, 0.095, 0.0036, np.empty(3),
                        np.empty(5, bool))
