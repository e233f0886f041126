"""What the commands in agents/ share."""

import sys


def fail(message):
  """A one-line error and exit status 2, not a traceback."""
  print(f'error: {message}', file=sys.stderr)
  sys.exit(2)
