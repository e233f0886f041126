"""What the commands in agents/ share: one-line errors, and task options from a flag."""

import json
import pathlib
import sys


def fail(message):
  """A one-line error and exit status 2, not a traceback."""
  print(f'error: {message}', file=sys.stderr)
  sys.exit(2)


def check_counts(**counts):
  """A one-line error unless every count given (a flag's name: its value) is at least 1."""
  for name, value in counts.items():
    if value < 1:
      fail(f'--{name} must be at least 1, got {value}')


def check_output(path, flag):
  """A one-line error, before any work, unless `path` can be written: its directory exists."""
  if path and not pathlib.Path(path).resolve().parent.is_dir():
    fail(f'{flag} {path}: no directory {pathlib.Path(path).resolve().parent} to write it in')


def task_kwargs(text, flag='--task_kwargs'):
  """The JSON object of task options in a flag's `text`; a one-line error if it is not one."""
  try:
    value = json.loads(text)
  except ValueError as e:
    fail(f'{flag} must be a JSON object of task options, e.g. \'{{"init": "fixed"}}\' ({e})')
  if not isinstance(value, dict):
    fail(f'{flag} must be a JSON object of task options, got {text}')
  return value


def randomization(name, task_options):
  """`task_options` with --randomization's `name` (none, train, held_out) over them, if given."""
  if name is None:
    return task_options
  return dict(task_options, randomization=None if name == 'none' else name)


def hand_orientation(text, task_options):
  """`task_options` with --hand_orientation's `text` over them, where it is given.

  `text` is a name (up, sideways, down, random) or JSON: a rotation matrix or a
  unit quaternion (w, x, y, z); a one-line error if it is neither.
  """
  if text is None:
    return task_options
  from dmgait import hand_orientation as orientations  # pylint: disable=g-import-not-at-top
  try:
    value = json.loads(text) if text.lstrip().startswith('[') else text
    value = orientations.checked(value)
  except ValueError as e:
    fail(f'--hand_orientation: {e}')
  return dict(task_options, hand_orientation=value)
