"""Blackboard key names shared by skills, and the rule every key name follows.

Skills exchange data only through declared blackboard keys (STYLE principle 8).
Each skill declares its ports (``Skill.INPUTS`` / ``Skill.OUTPUTS``) with a default
key from this module; a task tree may map a port to another name with ``in:`` /
``out:`` (``docs/trees.md``).

Key names are lower-case snake case, optionally in ``/``-separated namespaces
(``target_pose``, ``mug/pose``); they are stored on the py_trees blackboard under an
absolute name with a leading ``/``.
"""

from __future__ import annotations

import re

__all__ = (
    "FAILURE",
    "GRASP_PLAN",
    "GRASP_WIDTH",
    "KEY_PATTERN",
    "PLACE_TARGET",
    "TARGET_POSE",
    "is_valid_key",
)

#: What a blackboard key name looks like.
KEY_PATTERN = re.compile(r"[a-z][a-z0-9_]*(/[a-z][a-z0-9_]*)*")

#: The detected pose of the object to manipulate (written by detection).
TARGET_POSE = "target_pose"
#: The chosen grasp approach and its checked plan (written by plan_grasp, read by
#: pregrasp and grasp).
GRASP_PLAN = "grasp_plan"
#: The gripper opening measured once the grasp closed [m] (written by grasp).
GRASP_WIDTH = "grasp_width"
#: The latest typed failure of the run (a ``skills.failure.Failure``): every
#: skill writes it when it fails, the ``timeout`` decorator too; ``failed_with``
#: and ``recover`` read it.
FAILURE = "failure"
#: Where to put the held object down (written by place_target, read by place).
PLACE_TARGET = "place_target"


def is_valid_key(name: str) -> bool:
    """Return whether ``name`` is a valid blackboard key name.

    Args:
        name: candidate key, without the leading ``/``.

    Returns:
        ``True`` when it matches :data:`KEY_PATTERN`.
    """
    return KEY_PATTERN.fullmatch(name) is not None
