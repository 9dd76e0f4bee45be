"""py_trees behaviours for each capability, thin clients of ``world``."""

from skills.errors import SkillError

__all__ = ("SkillError",)
