"""Design targets with a per-take-over charge (s) in every plan (prototype by patching)."""
import sys
sys.path.insert(0, '/work/main')
from agents import cli  # noqa
from absl import app, flags
import numpy as np
from agents import reorient, sequencer
from dmgait import reorientation
flags.DEFINE_float('switch', 0.0, '')
flags.DEFINE_float('plan_tol', None, '')
flags.DEFINE_multi_string('set', [], 'NAME=VALUE sequencer constants')
flags.DEFINE_float('emergency', None, 'lift during a turn once sunk this far (m)')
flags.DEFINE_float('lift_press', None, '')
flags.DEFINE_float('lift_rise', None, '')
flags.DEFINE_bool('lift_all', False, 'non-touching tips press in too')
flags.DEFINE_float('z_rate_scale', None, 'plan with z rate times this')
flags.DEFINE_integer('hold', 0, 'control steps of zero action at each take-over, before the blend')
flags.DEFINE_integer('continuous', 0, 'replan every this many steps during a turn (0: only when made)')
orig_plan = reorientation.plan

def main(argv):
  S = flags.FLAGS.switch
  if flags.FLAGS.plan_tol is not None:
    sequencer._PLAN_TOLERANCE = flags.FLAGS.plan_tol
  def _plan(self, orientation, target, replan=False):
    rotation = target @ orientation.T
    acting = self.axis if replan else None
    rotation_ = np.asarray(rotation, float)
    # Re-implement candidates via orig plan internals.
    exact = [reorientation._turns(a, 'zxz') for a in reorientation._zxz(rotation_)]
    exact += [reorientation._turns(a, 'xzx') for a in reorientation._zxz(reorientation._SWAP_X_Z @ rotation_ @ reorientation._SWAP_X_Z.T)]
    import itertools
    cands = []
    for turns in exact:
      for kept in itertools.product((True, False), repeat=len(turns)):
        some = [t for t, k in zip(turns, kept) if k]
        if all(kept) or reorientation.rotation_angle(rotation_ @ reorientation.compose(some).T) <= sequencer._PLAN_TOLERANCE:
          cands.append(reorientation._merged(some))
    usable = [t for t in (reorientation._quicker_ways(c, self._rates) for c in cands) if t is not None]
    first, charge = sequencer.FIRST_AXIS, (0.0 if replan else sequencer.FIRST_CHARGE)
    def seconds(turns):
      elsewhere = bool(turns) and turns[0][0].lstrip('-') != first
      names = ([acting] if acting else []) + [a for a, _ in turns]
      takeovers = sum(a != b for a, b in zip(names, names[1:]))
      return sum(a / self._rates[ax] for ax, a in turns) + charge * elsewhere + S * takeovers
    turns = min(usable, key=seconds) if usable else None
    if turns is None and replan:
      twist = np.arctan2(rotation[1, 0] - rotation[0, 1], rotation[0, 0] + rotation[1, 1])
      turns = [('z', float(twist) % (2 * np.pi))]
    self.turns = [[a, g] for a, g in turns]
  sequencer.Sequencer._plan = _plan
  for kv in flags.FLAGS.set:
    k, v = kv.split('=')
    setattr(sequencer, k, type(getattr(sequencer, k))(float(v)))
  H = flags.FLAGS.hold
  if H:
    orig_sel = sequencer.Sequencer.select_action
    def select_hold(self, observation):
      if getattr(self, '_hold', 0) > 0:
        self._hold -= 1
        return np.zeros(len(observation['hand/joint_setpoints']))
      before = self.axis
      action = orig_sel(self, observation)
      if before is not None and self.axis is not None and self.axis != before:
        self._hold, self._blended = H - 1, 0
        return np.zeros(len(observation['hand/joint_setpoints']))
      return action
    sequencer.Sequencer.select_action = select_hold
  K = flags.FLAGS.continuous
  if K:
    from agents.sequencer import _matrix
    def observe(self, action, next_timestep):
      if self._sensing == 'hand':
        return orig_observe(self, action, next_timestep)
      orientation = _matrix(next_timestep.observation, 'object_orientation')
      if self.turns and self.axis == self.turns[0][0]:
        step = reorientation.rotation_vector(orientation @ self._orientation.T)
        if self._turned(float(step @ sequencer.AXES[self.axis])):
          self._nudging = False
          self._plan(orientation, self._target, replan=True)
        elif self._stalled():
          other = next((a for a in self._policies if a.lstrip('-') != self.axis.lstrip('-')), None)
          if other is not None:
            self.turns.insert(0, [other, sequencer.NUDGE_RAD])
            self._progress = None
            self.stalls += 1
            self._nudging = True
        elif not getattr(self, '_nudging', False):
          self._count = getattr(self, '_count', 0) + 1
          if self._count % K == 0:
            progress = self._progress
            self._plan(orientation, self._target, replan=True)
            if self.turns and self.turns[0][0] == self.axis:
              self._progress = progress
            elif self.turns:
              self.turns_made += 1
              self._progress = None
      elif not self.turns:
        self._plan(orientation, self._target, replan=True)
      self._orientation = orientation
    orig_observe = sequencer.Sequencer.observe
    sequencer.Sequencer.observe = observe
  if flags.FLAGS.emergency is not None:
    E = flags.FLAGS.emergency
    orig_select = sequencer.Sequencer.select_action
    from dmgait import grasp
    def select_action(self, observation):
      if self._lift is not None and self.turns and self.axis is not None and self.axis == self.turns[0][0]:
        sunk = grasp.GRASP_CENTRE[2] - float(np.asarray(observation['object_position'])[2])
        n = getattr(self, '_em', 0)
        if (sunk > E and n == 0) or (0 < n < sequencer.MAX_LIFT_STEPS and sunk > 0):
          self._em = n + 1
          self.lifts += 1
          return self._lift.action(observation)
        if n and sunk <= 0 or n >= sequencer.MAX_LIFT_STEPS:
          self._em = 0 if sunk <= E else n
      return orig_select(self, observation)
    sequencer.Sequencer.select_action = select_action
  if flags.FLAGS.lift_press is not None or flags.FLAGS.lift_rise is not None:
    init = sequencer.Lift.__init__
    kw = {}
    if flags.FLAGS.lift_press is not None: kw['press'] = flags.FLAGS.lift_press
    if flags.FLAGS.lift_rise is not None: kw['rise'] = flags.FLAGS.lift_rise
    def new_init(self, physics, hand, action_scale, **k):
      init(self, physics, hand, action_scale, **kw)
    sequencer.Lift.__init__ = new_init
  if flags.FLAGS.z_rate_scale is not None:
    lr = reorient.load_runs
    def load_runs(runs):
      p, r, st = lr(runs)
      r = dict(r); r['z'] *= flags.FLAGS.z_rate_scale
      return p, r, st
    reorient.load_runs = load_runs
  reorient.main(argv)
if __name__ == '__main__':
  app.run(main)
