"""What the commands in agents/ share: the process's defaults, and one-line errors.

A command imports this first, before anything loads MuJoCo's renderer or JAX,
so that the defaults reach them: OSMesa rendering, and one XLA thread per
process, since the Ray workers own the cores.
"""

import os
import sys

os.environ.setdefault('MUJOCO_GL', 'osmesa')
os.environ.setdefault('XLA_FLAGS', '--xla_cpu_multi_thread_eigen=false '
                      'intra_op_parallelism_threads=1')


def fail(message):
  """A one-line error and exit status 2, not a traceback."""
  print(f'error: {message}', file=sys.stderr)
  sys.exit(2)
