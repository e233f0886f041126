"""dmgait's agents: PPO, its evaluation and figures, and re-orientation by sequencing.

Importing the package sets the process's defaults before anything loads
MuJoCo's renderer or JAX: OSMesa rendering, and one XLA thread per process,
since the Ray workers own the cores. It also quiets what means nothing to a
user: TensorFlow Probability's deprecation warnings, and JAX's word that it
found no TPU.
"""

import importlib
import logging
import os
import warnings

os.environ.setdefault('MUJOCO_GL', 'osmesa')
os.environ.setdefault('XLA_FLAGS', '--xla_cpu_multi_thread_eigen=false '
                      'intra_op_parallelism_threads=1')
# After composer's environment, which asks for every DeprecationWarning.
importlib.import_module('dm_control.composer.environment')
warnings.filterwarnings('ignore', category=DeprecationWarning, module='tensorflow_probability')
logging.getLogger('jax._src.xla_bridge').setLevel(logging.WARNING)
