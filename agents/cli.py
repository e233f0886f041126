"""What the commands in agents/ share: one-line errors, and task options from a flag."""

import json
import sys


def fail(message):
  """A one-line error and exit status 2, not a traceback."""
  print(f'error: {message}', file=sys.stderr)
  sys.exit(2)


def task_kwargs(text, flag='--task_kwargs'):
  """The JSON object of task options in a flag's `text`; a one-line error if it is not one."""
  try:
    value = json.loads(text)
  except ValueError as e:
    fail(f'{flag} must be a JSON object of task options, e.g. \'{{"init": "fixed"}}\' ({e})')
  if not isinstance(value, dict):
    fail(f'{flag} must be a JSON object of task options, got {text}')
  return value
