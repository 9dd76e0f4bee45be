"""py_trees behaviours for each capability, thin clients of ``world``.

Notation: a *skill* is a leaf behaviour (:class:`Skill`); its *params* are the
constants from the tree file; its *ports* are named blackboard slots (``INPUTS``,
``OUTPUTS``) mapped to blackboard keys; a *failure* is a typed reason with the
node path and the sim time [s] at which it happened.
"""

from skills.conditions import Condition
from skills.context import Clock, SkillContext
from skills.errors import (
    InputTypeError,
    InvalidKeyError,
    MissingInputError,
    SkillError,
    SkillSetupError,
    UnknownPortError,
)
from skills.failure import (
    NODE_PATH_SEPARATOR,
    Failure,
    FailureReason,
    FailureSource,
    node_path,
)
from skills.skill import NoParams, Skill

__all__ = (
    "NODE_PATH_SEPARATOR",
    "Clock",
    "Condition",
    "Failure",
    "FailureReason",
    "FailureSource",
    "InputTypeError",
    "InvalidKeyError",
    "MissingInputError",
    "NoParams",
    "Skill",
    "SkillContext",
    "SkillError",
    "SkillSetupError",
    "UnknownPortError",
    "node_path",
)
