"""dmgait's agents: PPO, its evaluation and figures, and re-orientation by sequencing.

Importing the package sets the process's defaults before anything loads
MuJoCo's renderer or JAX: OSMesa rendering, and one XLA thread per process,
since the Ray workers own the cores.
"""

import os

os.environ.setdefault('MUJOCO_GL', 'osmesa')
os.environ.setdefault('XLA_FLAGS', '--xla_cpu_multi_thread_eigen=false '
                      'intra_op_parallelism_threads=1')
