"""Errors raised by ``skills``: one base, specific subclasses that carry data."""

from __future__ import annotations

from collections.abc import Iterable

from common.errors import InputError

__all__ = (
    "InputTypeError",
    "InvalidKeyError",
    "MissingInputError",
    "SkillError",
    "SkillInputError",
    "SkillSetupError",
    "UnknownPortError",
)


class SkillError(Exception):
    """Base of every error raised by ``skills``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """


class SkillSetupError(SkillError):
    """A skill was set up without what it needs, or used before ``setup``.

    Args:
        skill: the node name.
        problem: what is missing, one sentence.

    Attributes:
        skill, problem: as given.
    """

    def __init__(self, skill: str, problem: str) -> None:
        self.skill = skill
        self.problem = problem
        super().__init__(f"skill {skill!r}: {problem}")


class SkillInputError(SkillSetupError, InputError):
    """A skill's setup met bad user input (exit code 2 on the command line).

    A named file, approach or primitive that cannot be used.

    Args:
        skill: the node name.
        error: the input error, whose file, line and valid choices the message
            keeps.
    """

    def __init__(self, skill: str, error: InputError) -> None:
        self.skill = skill
        InputError.__init__(
            self,
            f"skill {skill!r}: {error.problem}",
            source=error.source,
            line=error.line,
            choices=error.choices,
            fix=error.fix,
        )


class UnknownPortError(SkillError):
    """A blackboard port name the skill does not declare.

    Args:
        skill: the skill class name.
        port: the offending port.
        direction: ``"input"`` or ``"output"``.
        available: the ports the skill declares in that direction.

    Attributes:
        skill, port, direction, available: as given.
    """

    def __init__(
        self, skill: str, port: str, direction: str, available: Iterable[str]
    ) -> None:
        self.skill = skill
        self.port = port
        self.direction = direction
        self.available = tuple(available)
        choices = ", ".join(self.available) or "(none)"
        super().__init__(
            f"{skill} has no {direction} port {port!r}; valid choices: {choices}"
        )


class MissingInputError(SkillError):
    """A skill read an input whose blackboard key holds no value yet.

    Args:
        skill: the node name.
        port: the input port.
        key: the blackboard key it is mapped to.

    Attributes:
        skill, port, key: as given.
    """

    def __init__(self, skill: str, port: str, key: str) -> None:
        self.skill = skill
        self.port = port
        self.key = key
        super().__init__(
            f"skill {skill!r} read input {port!r} from blackboard key {key!r}, "
            "which no node has written yet; order the writer before it in the tree"
        )


class InputTypeError(SkillError, TypeError):
    """A blackboard input held a value of another type than the skill expects.

    Args:
        skill: the node name.
        port: the input port.
        expected: the type the skill asked for.
        got: the type found on the blackboard.

    Attributes:
        skill, port, expected, got: as given.
    """

    def __init__(self, skill: str, port: str, expected: type, got: type) -> None:
        self.skill = skill
        self.port = port
        self.expected = expected
        self.got = got
        super().__init__(
            f"skill {skill!r} input {port!r} holds a {got.__name__}, "
            f"expected {expected.__name__}; check which node writes that key"
        )


class InvalidKeyError(SkillError, ValueError):
    """A blackboard key name that breaks the naming rule of ``skills.keys``.

    Args:
        key: the offending name.

    Attributes:
        key: as given.
    """

    def __init__(self, key: str) -> None:
        self.key = key
        super().__init__(
            f"invalid blackboard key {key!r}: use lower-case snake case, optionally "
            "with '/'-separated namespaces (e.g. 'target_pose', 'mug/pose')"
        )
