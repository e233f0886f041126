"""Stable Grasp Sampling, the paper's Alg. 1: the initial states that make exploration work."""

import numpy as np
import tqdm

from dmgait import geometry
from dmgait import grasp
from dmgait import grasp_bank
from dmgait.initializers import settled_grasps


class StableGraspSampler(settled_grasps.SettledGrasps):
  """Stable Grasp Sampling: diverse settled grasps with at least `min_contacts`.

  Object pose: the grasp centre plus Gaussian noise; orientation a uniform turn
  about the task's axis of the object's canonical pose, then a small tilt about
  a random perpendicular axis. Hand pose: each fingertip's centre drawn in an
  annulus around the object, in that finger's sector, whose inner radius lies
  inside the object and outer radius outside it, so that a fingertip is about
  as likely to touch as to stay free.
  """

  def __init__(self, hand, obj, axis, bank_size=1000, settle_time=0.5,
               min_contacts=2, annulus=(0.7, 1.3), sector=np.deg2rad(40.0),
               height_spread=0.4, position_noise=0.005, max_tilt=0.15, seed=0,
               cache_dir=None):
    """Initializes the sampler.

    Args:
      hand: the `Hand`.
      obj: the `Object`.
      axis: the task's rotation axis in the hand frame.
      bank_size: how many grasps the bank holds.
      settle_time: t_s, how long (s) a sampled grasp settles before the test.
      min_contacts: n_c,min, the fewest fingertips on the object to keep it.
      annulus: inner and outer radius of the fingertip-centre annulus, in units
        of the distance at which a fingertip centre touches the object in that
        direction.
      sector: width (rad) of each finger's sector of the annulus.
      height_spread: each fingertip's direction from the object's centre rises
        or falls by up to this slope.
      position_noise: std (m) of the object's position about the grasp centre.
      max_tilt: largest tilt (rad) of the object's axis away from the task axis.
      seed: the seed of the bank; episodes draw from it with their own seed.
      cache_dir: where banks are kept; `grasp_bank.default_dir()` if None.
    """
    super().__init__(hand, obj, axis, settle_time)
    self._sampler = dict(
        bank_size=int(bank_size), min_contacts=int(min_contacts),
        annulus=[float(a) for a in annulus], sector=float(sector),
        height_spread=float(height_spread), position_noise=float(position_noise),
        max_tilt=float(max_tilt), seed=int(seed))
    self._cache_dir = cache_dir

  def _params(self):
    return dict(super()._params(), **self._sampler)

  @property
  def min_contacts(self):
    return self._sampler['min_contacts']

  def _make_bank(self, physics, key):
    return grasp_bank.load_or_build(
        self.bank_path(key), key, lambda: self._sample_bank(physics))

  def bank_path(self, key, prefix=''):
    """Where the bank of `key` lives: banks of other models or settings lie beside it."""
    axis = '_'.join(f'{a:+.3f}' for a in self._axis)
    name = f'{prefix}{self._object.shape}_{axis}_{key[:12]}.npz'
    path = grasp_bank.default_dir() if self._cache_dir is None else self._cache_dir
    return f'{path}/{name}'

  def _sample_bank(self, physics):
    rng = np.random.RandomState(self._sampler['seed'])
    rows, attempts = [], 0
    # Built once per model and settings, then cached: say so, and show progress.
    bar = tqdm.tqdm(total=self._sampler['bank_size'], unit='grasp', leave=False,
                    desc=f'Sampling stable grasps of the {self._object.shape} (once, then cached)',
                    mininterval=2.0)
    with bar:
      while len(rows) < self._sampler['bank_size']:
        attempts += 1
        state = self.settle(physics, *self.sample_pose(physics, rng))
        if state.num_contacts >= self.min_contacts and not state.dropped:
          rows.append(settled_grasps.snapshot(physics, state))
          bar.update()
        if attempts > 100 * self._sampler['bank_size']:
          raise RuntimeError(
              f'Stable Grasp Sampling kept {len(rows)} of {attempts} grasps of the '
              f'{self._object.shape}; the annulus or the hand cannot hold it.')
    return settled_grasps.stack(rows, attempts)

  def sample_pose(self, physics, rng):
    """Draws (object position, object quaternion, fingertip targets), hand frame."""
    s = self._sampler
    position = np.array(grasp.GRASP_CENTRE) + rng.normal(0.0, s['position_noise'], 3)
    turn = geometry.axis_angle_quat(self._axis, rng.uniform(0.0, 2 * np.pi))
    tilt_axis = np.cross(self._axis, rng.normal(size=3))
    tilt = geometry.axis_angle_quat(tilt_axis / np.linalg.norm(tilt_axis),
                            rng.uniform(0.0, s['max_tilt']))
    quaternion = geometry.mul_quat(tilt, turn)
    count = len(self._hand.fingertips)
    azimuth = self._hand.finger_azimuths + rng.uniform(-0.5, 0.5, count) * s['sector']
    height = rng.uniform(-1.0, 1.0, count) * s['height_spread']
    outward = geometry.directions(azimuth, height)
    reach = rng.uniform(*s['annulus'], count) * self.touching_distances(
        physics, position, quaternion, outward)
    return position, quaternion, position + reach[:, None] * outward
