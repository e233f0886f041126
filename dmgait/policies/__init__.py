"""The shipped policies, in numpy: a trained gait without JAX, Ray or a checkout.

    from dmgait import policies, suite

    policy = policies.load('gait_cube_z')
    env = suite.load('hand', policy.task, task_kwargs=policy.task_kwargs)
    timestep = env.reset()
    while not timestep.last():
      timestep = env.step(policy(timestep.observation))

Each is the mean action of a run's policy, with the run's observation
normaliser: the ten axis policies `gait_<object>_<axis>` (the committed
`runs/gait_<object>_<axis>`) and the pairs the re-orientation sequences,
`reorient_<object>/z` and `reorient_<object>/x`. The weights are package data,
one `.npz` each, read without pickles; `agents/export_policies.py` writes them
from the runs.
"""

import functools
import importlib.resources
import io
import json

import numpy as np

from dmgait.policies import inputs
from dmgait.policies import numpy_networks

_METADATA = '__metadata__'


class Policy:
  """A trained policy's mean action for a dm_env observation of its task.

  Attributes:
    name: its name in `available()`.
    task: the task it was trained on, for `suite.load('hand', task, ...)`.
    task_kwargs: the task options it expects (its observations, physics,
      initial states), for `suite.load`'s `task_kwargs`.
    observation_keys: the observations it reads.
    run: the run directory it comes from, and `env_steps` it trained for.
  """

  def __init__(self, name, metadata, arrays):
    self.name = name
    self.task = metadata['task']
    self.task_kwargs = metadata['task_kwargs']
    self.observation_keys = tuple(metadata['observation_keys'])
    self.run, self.env_steps = metadata['run'], metadata['env_steps']
    params = {}
    for key, value in arrays.items():
      if key.startswith('params/'):
        module, parameter = key[len('params/'):].rsplit('/', 1)
        params.setdefault(module, {})[parameter] = value
    self._networks = numpy_networks.NumpyPolicy(params, metadata['finger_shared'],
                                                metadata['finger_index'])
    self._flatten = inputs.Flattener(self.observation_keys, metadata['finger_shared'])
    mean, std, clip = arrays['observation_mean'], arrays['observation_std'], metadata['clip']
    self._normalize = lambda x: np.clip((x - mean) / std, -clip, clip)

  def __call__(self, observation):
    """The action (the policy's mean) for `observation`, a dm_env observation dict."""
    missing = [k for k in self.observation_keys if k not in observation]
    if missing:
      raise ValueError(f'policy {self.name!r} reads {", ".join(missing)}, which the '
                       'observation lacks; load its task with task_kwargs=policy.task_kwargs')
    return self._networks.mean(self._normalize(self._flatten(observation)))

  def __repr__(self):
    return f'Policy({self.name!r}, task={self.task!r}, run={self.run!r})'


def _data():
  return importlib.resources.files(__name__) / 'shipped'


@functools.cache
def _index():
  return json.loads((_data() / 'index.json').read_text())


def available():
  """The names of the shipped policies, sorted."""
  return tuple(sorted(_index()))


def load(name):
  """The shipped policy `name` (one of `available()`), or ValueError."""
  if name not in _index():
    raise ValueError(f'no shipped policy {name!r}; available: {", ".join(available())}')
  with (_data() / _index()[name]).open('rb') as f, np.load(f, allow_pickle=False) as stored:
    arrays = {key: stored[key] for key in stored.files}
  metadata = json.loads(arrays.pop(_METADATA).tobytes())
  return Policy(name, metadata, arrays)


def to_bytes(metadata, params, observation_mean, observation_std):
  """A policy's `.npz` file: its metadata (JSON), parameters and normaliser."""
  arrays = {f'params/{module}/{parameter}': np.asarray(value, np.float32)
            for module, values in params.items() for parameter, value in values.items()}
  buffer = io.BytesIO()
  np.savez(buffer, **{_METADATA: np.frombuffer(json.dumps(metadata).encode(), np.uint8)},
           observation_mean=np.asarray(observation_mean, np.float64),
           observation_std=np.asarray(observation_std, np.float64), **arrays)
  return buffer.getvalue()
