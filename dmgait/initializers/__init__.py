"""Initial states: Stable Grasp Sampling (the paper's Alg. 1) and its fixed baseline.

Both place the object, put each fingertip at a target by inverse kinematics, set
joint positions and set-points alike, and let the physics settle for `t_s`
seconds; the soft contacts resolve any overlap. SGS draws many such grasps into
a bank on disk, so a reset only copies a stored state and never recompiles.
One module each, as in `dm_control.composer.initializers`.
"""

from dmgait.initializers.fixed_grasp import FixedGrasp
from dmgait.initializers.settled_grasps import SettledGrasps
from dmgait.initializers.stable_grasp_sampler import StableGraspSampler
