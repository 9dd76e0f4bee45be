r"""Motion maths: dynamic movement primitives learned from demonstration.

numpy and scipy only; no simulator, no behaviour trees, no rendering.

Notation (Ijspeert et al. 2013; the paper's eq. 1, 6, 7):

* :math:`t` time [s]; :math:`\tau` the duration of a motion [s] (temporal scaling);
* :math:`x` the phase, :math:`\tau \dot x = -\alpha_x x`, from 1 to
  :math:`e^{-\alpha_x}` at :math:`t = \tau`;
* :math:`y, \dot y, \ddot y` position, velocity, acceleration of one dimension;
  :math:`y_0` the start, :math:`g` the goal;
* :math:`K = \alpha_y \beta_y`, :math:`D = \alpha_y`:
  :math:`\tau^2 \ddot y = K (g - y) - D \tau \dot y + u(x)`;
* :math:`\psi_i(x) = \exp(-h_i (x - c_i)^2)` basis functions, :math:`w_i` weights,
  :math:`s(x) = x \sum_i \psi_i w_i / \sum_i \psi_i` the learned shape;
* formulations: "ijspeert" :math:`u = (g - y_0) s(x)` (eq. 6); "hoffmann"
  :math:`u = K (s(x) - (g - y_0) x)` (Hoffmann et al. 2009), which keeps the shape
  for any start and goal.

Arrays are ``(n_steps,)`` for times and ``(n_steps, n_dims)`` for samples; positions
are in the robot's base frame (x forward, y left, z up, metres; angles in radians).
"""

from primitives.basis import DEFAULT_ALPHA_X, PAPER_ALPHA_X, BasisFunctions, WidthRule
from primitives.coupling import CouplingTerm
from primitives.demonstration import (
    PAPER_DIMS,
    Demonstration,
    load_demonstration,
    smooth_demonstration,
    write_trajectory_csv,
)
from primitives.dmp import DEFAULT_DT_S, DEFAULT_FRAME, DEFAULT_N_BASIS, DMP
from primitives.errors import (
    DemonstrationError,
    InvalidArgumentError,
    LibraryError,
    MotionNotStartedError,
    NoMatchingPrimitiveError,
    PrimitiveError,
    PrimitiveFileError,
    UnknownNameError,
    UnsupportedSchemaError,
)
from primitives.formulation import FORMULATIONS, Formulation
from primitives.learning import REGRESSIONS, LearningOptions, Regression
from primitives.library import (
    PrimitiveChoice,
    PrimitiveContext,
    PrimitiveLibrary,
    SelectionRule,
    default_library_path,
)
from primitives.primitive_file import load_primitive, save_primitive
from primitives.provenance import Provenance
from primitives.stepper import DEFAULT_PHASE_STOP_GAIN, DMPStepper, coupled_rollout
from primitives.trajectory import Trajectory

__all__ = (
    "DEFAULT_ALPHA_X",
    "DEFAULT_DT_S",
    "DEFAULT_FRAME",
    "DEFAULT_N_BASIS",
    "DEFAULT_PHASE_STOP_GAIN",
    "DMP",
    "FORMULATIONS",
    "PAPER_ALPHA_X",
    "PAPER_DIMS",
    "REGRESSIONS",
    "BasisFunctions",
    "CouplingTerm",
    "DMPStepper",
    "Demonstration",
    "DemonstrationError",
    "Formulation",
    "InvalidArgumentError",
    "LearningOptions",
    "LibraryError",
    "MotionNotStartedError",
    "NoMatchingPrimitiveError",
    "PrimitiveChoice",
    "PrimitiveContext",
    "PrimitiveError",
    "PrimitiveFileError",
    "PrimitiveLibrary",
    "Provenance",
    "Regression",
    "SelectionRule",
    "Trajectory",
    "UnknownNameError",
    "UnsupportedSchemaError",
    "WidthRule",
    "coupled_rollout",
    "default_library_path",
    "load_demonstration",
    "load_primitive",
    "save_primitive",
    "smooth_demonstration",
    "write_trajectory_csv",
)
