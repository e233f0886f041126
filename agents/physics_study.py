"""The physics-step study: what a longer MuJoCo step saves, and what it costs the task.

    python agents/physics_study.py --out runs/figures/physics_study.json

For each --setting (fields of `dmgait.task.PhysicsOptions`, such as
`timestep=0.01,cone=pyramidal`), all in one process so that the speeds compare:

- speed: control steps/s of random actions on the cube and env.step over the
  raw MuJoCo calls it makes (`dmgait.benchmark`), measured in --rounds
  rounds that each visit every setting, medians reported;
- grasps: SGS acceptance, the mean fingertips on the object of the banked
  grasps, and the share of --grasps of them still held after --hold s of zero
  action, on the sphere and the cube;
- the scripted gait from the fixed grasp, 30 s on the sphere and the cylinder:
  radians turned, and the time of a drop;
- touch: the normal force fingertip 0 reads under a known press, as a ratio;
- the shipped sphere policy (--run, trained at its own step) evaluated over
  --episodes episodes: median radians and drops.
"""

import json
import statistics

from agents import cli  # First: importing agents sets the process's defaults.
from absl import app  # pylint: disable=g-import-not-at-top
from absl import flags
import numpy as np

from agents.ppo import checkpoints
from agents.ppo import evaluation
from agents.ppo import loading
from dmgait import atomic
from dmgait import benchmark
from dmgait import grasp_report
from dmgait import metrics
from dmgait import probes
from dmgait import scripted_gait
from dmgait import suite
from dmgait import task as task_module

_SETTINGS = flags.DEFINE_multi_string(
    'setting', ['timestep=0.002', 'timestep=0.0025', 'timestep=0.005', 'timestep=0.01',
                'timestep=0.01,cone=pyramidal', 'timestep=0.01,iterations=20,ls_iterations=10',
                'timestep=0.01,noslip_iterations=5', 'timestep=0.01,impratio=1'],
    'Physics settings to compare, each a comma-separated list of PhysicsOptions fields; '
    'unnamed fields keep their defaults. Repeat the flag for each setting.')
_RUN = flags.DEFINE_string('run', 'runs/gait_sphere_z', 'The trained run to evaluate at each setting.')
_EPISODES = flags.DEFINE_integer('episodes', 20, 'Evaluation episodes of the run\'s policy.')
_GRASPS = flags.DEFINE_integer('grasps', 50, 'Banked grasps tested for stability per object.')
_BANK_SIZE = flags.DEFINE_integer('bank_size', 1000, 'Grasps in each SGS bank (the task\'s default; fewer for a quick look).')
_HOLD = flags.DEFINE_float('hold', 10.0, 'Seconds of zero action a grasp must survive.')
_SPEED_STEPS = flags.DEFINE_integer('speed_steps', 2000, 'Control steps timed per setting and round.')
_ROUNDS = flags.DEFINE_integer('rounds', 3, 'Rounds of speed measurements over all settings.', lower_bound=1)
_OUT = flags.DEFINE_string('out', None, 'Also write the results here as JSON.')
_PRESS_FORCES = (0.5, 1.0, 2.0)  # N, on fingertip 0 along the palm's normal.



def speed(options, seed):
  """Control steps/s of random actions on the cube, and env.step / its raw MuJoCo calls."""
  env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(
      random=seed, physics=options, bank_size=_BANK_SIZE.value))
  env_s, raw_s = benchmark.time_steps(env, _SPEED_STEPS.value, seed)
  env.close()
  return _SPEED_STEPS.value / env_s.sum(), benchmark.ratios(env_s, raw_s)[1]


def grasps(options, shape):
  """SGS acceptance, mean banked contacts, and the share held `--hold` s."""
  env = suite.load('hand', f'gait_{shape}_z', task_kwargs=dict(
      random=0, physics=options, bank_size=_BANK_SIZE.value))
  env.reset()
  sampler = env.task.initializer
  count = min(_GRASPS.value, len(sampler.bank['qpos']))
  held = 0
  for i in range(count):
    env.reset()
    sampler.restore(env.physics, i)
    held += grasp_report.seconds_held(env, _HOLD.value) >= _HOLD.value
  histogram = sampler.contact_histogram
  env.close()
  return dict(acceptance=sampler.acceptance_rate,
              mean_contacts=float(histogram @ np.arange(len(histogram)) / histogram.sum()),
              held=held / count)


def gait(options, shape):
  """The scripted gait's 30 s from the fixed grasp: radians and the drop's time."""
  env = metrics.PhysicalMetrics(suite.load(
      'hand', f'gait_{shape}_z', task_kwargs=dict(init='fixed', physics=options)))
  policy = scripted_gait.ScriptedGait(env)
  timestep = env.reset()
  while not timestep.last():
    timestep = env.step(policy(timestep))
  summary = env.summary()
  env.close()
  return dict(rotation_rad=summary['rotation_rad'], regrasps=summary['regrasps'],
              drop_s=summary['time_to_drop_s'] if summary['dropped'] else None)


def touch(options):
  """Fingertip 0's normal force over the known press, for each press."""
  env = suite.load('hand', 'gait_cube_z', task_kwargs=dict(init='fixed', physics=options))
  ratios = []
  for force in _PRESS_FORCES:
    env.reset()
    probes.press(env, 0, (0.0, 0.0, 1.0), force)
    ratios.append(float(env.task.hand.touch.forces[0]) / force)
  env.close()
  return ratios


def policy(options, run_settings):
  """The run's greedy policy over `--episodes` SGS episodes at this setting."""
  kwargs = dict(physics=options)
  if run_settings['task_kwargs']['init'] == 'sgs':
    kwargs['bank_size'] = _BANK_SIZE.value
  result, _ = evaluation.evaluate_run(_RUN.value, _EPISODES.value, 1000, **kwargs)
  return {k: result[k] for k in ('rotation_rad_median', 'rotation_rad_mean', 'drop_rate',
                                 'regrasps_median')}


def main(argv):
  del argv  # Unused.
  try:
    settings_list = [task_module.parse_physics(text) for text in _SETTINGS.value]
    run_settings, _, _ = loading.load_run(_RUN.value)
  except (ValueError, checkpoints.CheckpointError) as e:
    cli.fail(e)
  names = [','.join(f'{k}={v}' for k, v in s.items()) or 'default' for s in settings_list]
  speeds = {name: [] for name in names}
  for round_ in range(_ROUNDS.value):  # Every setting in each round: the machine drifts.
    for name, options in zip(names, settings_list):
      speeds[name].append(speed(options, round_))
  results = {}
  for name, options in zip(names, settings_list):
    rates, overheads = zip(*speeds[name])
    result = results[name] = dict(control_steps_per_s=statistics.median(rates),
                                  env_over_raw=statistics.median(overheads))
    measurements = [(f'grasps_{shape}', grasps, (shape,)) for shape in ('sphere', 'cube')]
    measurements += [(f'gait_{shape}', gait, (shape,)) for shape in ('sphere', 'cylinder')]
    measurements += [('touch_force_ratio', touch, ()),
                     ('policy', policy, (run_settings,))]
    for key, measure, args in measurements:
      try:
        result[key] = measure(options, *args)
      except RuntimeError as e:  # A setting too coarse to settle a grasp: evidence too.
        result[key] = dict(error=str(e))
    print(f'{name}: {json.dumps(result)}', flush=True)
  reference = results[names[0]]['control_steps_per_s']
  print(f'\n{"setting":52s} {"speed":>6s} {"env/raw":>7s} {"held s/c":>9s} '
        f'{"accept s/c":>10s} {"gait sph":>9s} {"gait cyl":>9s} {"touch":>5s} '
        f'{"policy rad":>10s} {"drops":>5s}')
  for name in names:
    r = results[name]
    cell = lambda key, field, form: (
        'error' if 'error' in r[key] else format(r[key][field], form))
    gaits = ['error' if 'error' in r[f'gait_{s}'] else '{:.2f}{}'.format(
        r[f'gait_{s}']['rotation_rad'], '' if r[f'gait_{s}']['drop_s'] is None else 'D')
             for s in ('sphere', 'cylinder')]
    touch_ratio = ('error' if isinstance(r['touch_force_ratio'], dict)
                   else f'{np.mean(r["touch_force_ratio"]):.3f}')
    print(f'{name:52s} {r["control_steps_per_s"] / reference:5.2f}x {r["env_over_raw"]:7.3f} '
          f'{cell("grasps_sphere", "held", ".0%"):>4s}/{cell("grasps_cube", "held", ".0%"):>4s} '
          f'{cell("grasps_sphere", "acceptance", ".0%"):>4s}/'
          f'{cell("grasps_cube", "acceptance", ".0%"):>4s} {gaits[0]:>9s} {gaits[1]:>9s} '
          f'{touch_ratio:>5s} {cell("policy", "rotation_rad_median", ".2f"):>10s} '
          f'{cell("policy", "drop_rate", ".0%"):>5s}')
  print(f'(speed: control steps/s over the first setting\'s, {reference:.0f}/s; D: dropped; '
        'error: a grasp did not settle)')
  if _OUT.value:
    atomic.write_bytes(_OUT.value, json.dumps(
        dict(run=_RUN.value, episodes=_EPISODES.value, grasps=_GRASPS.value,
             hold_s=_HOLD.value, press_forces=_PRESS_FORCES, settings=results),
        indent=2).encode())


if __name__ == '__main__':
  app.run(main)
