"""The base of every skill: a py_trees behaviour with typed params and ports.

A skill is a leaf of a task tree: a non-blocking client of ``world/`` that works
out its next command each tick and reports RUNNING, SUCCESS or FAILURE with a typed
reason. The contract is written on :class:`Skill`; ``docs/trees.md`` shows how a
tree file configures one.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import Any, ClassVar, Generic, TypeVar, final

import py_trees
from py_trees.common import Access, Status

from common.yaml_spec import SPEC_CONFIG
from skills.context import SkillContext
from skills.errors import (
    InputTypeError,
    InvalidKeyError,
    MissingInputError,
    SkillSetupError,
    UnknownPortError,
)
from skills.failure import Fact, Failure, FailureReason, node_path
from skills.keys import FAILURE, is_valid_key

__all__ = ("NoParams", "Skill")

P = TypeVar("P")
T = TypeVar("T")

#: Methods a skill must not override: py_trees and this base own them.
_SEALED = ("tick", "tick_once", "stop", "setup", "fail", "read", "write")
#: The blackboard client's name for the failure key (not a declared port).
_FAILURE_PORT = "_failure"


@dataclasses.dataclass(frozen=True, slots=True, kw_only=True)
class NoParams:
    """The params of a skill that takes none (an empty ``params:`` mapping)."""

    __pydantic_config__ = SPEC_CONFIG


class Skill(py_trees.behaviour.Behaviour, Generic[P]):
    """A py_trees leaf with typed params, declared blackboard ports and typed failures.

    Contract for a subclass (template method: the base owns ``setup``, ``fail``
    and the blackboard; py_trees owns ``tick`` and ``stop``):

    - ``Params``: a frozen dataclass with ``__pydantic_config__ = SPEC_CONFIG``
      (unknown keys are errors), units in field names (``standoff_m``). The tree
      loader builds it from the node's ``params:`` mapping with
      :func:`common.parse_spec`, so a wrong name or type fails before the first
      tick with file and line. Declare the class as ``Skill[MyParams]`` and set
      ``Params = MyParams``; ``self.params`` is then typed.
    - ``INPUTS`` / ``OUTPUTS``: port name -> default blackboard key (a constant of
      :mod:`skills.keys`). The base registers every port with the blackboard in
      ``__init__`` (READ for inputs, WRITE for outputs), remapped to the key the
      tree gives in ``in:`` / ``out:``. Use :meth:`read` and :meth:`write`; never
      touch the blackboard otherwise.
    - :meth:`on_setup` (optional): take the handles the skill needs from the
      context and verify them (joint names, frames, the primitive it will use);
      raise :class:`skills.errors.SkillSetupError` when something is missing. It
      runs once, before the first tick, with no sim stepping.
    - ``initialise()``: start a new goal; runs each time the node is entered from a
      non-RUNNING state (py_trees lifecycle).
    - ``update() -> Status``: poll and command, fast and non-blocking. Return
      RUNNING, SUCCESS, or ``self.fail(reason, message)``; never FAILURE bare.
    - ``terminate(new_status)``: cancel or hold and release. It runs on SUCCESS,
      FAILURE and on preemption (INVALID), where it must leave the robot safe
      (e.g. holding its current pose). It never sets ``self.status``.
    - Never read the wall clock, sleep, step the sim or create a random generator:
      use ``self.context.clock`` and ``self.context.rng``.
    - Never override ``tick``, ``tick_once``, ``stop``, ``setup``, ``fail``,
      ``read`` or ``write`` (checked when the class is defined).

    Args:
        name: the node name (default: the class name in lower case).
        params: the validated params (default: ``Params()``, when every field
            has a default).
        inputs: input port -> blackboard key overrides (``in:`` in a tree).
        outputs: output port -> blackboard key overrides (``out:`` in a tree).

    Raises:
        UnknownPortError: ``inputs`` or ``outputs`` name a port not declared.
        InvalidKeyError: a blackboard key breaks the naming rule.
        TypeError: ``params`` is not an instance of ``Params`` or is missing.
    """

    #: The params dataclass; subclasses replace it.
    Params: ClassVar[type[Any]] = NoParams
    #: Input port -> default blackboard key.
    INPUTS: ClassVar[Mapping[str, str]] = MappingProxyType({})
    #: Input ports the skill uses when a node wrote them and does without
    #: otherwise (read with :meth:`has` first); a tree need not write them.
    OPTIONAL_INPUTS: ClassVar[frozenset[str]] = frozenset()
    #: Output port -> default blackboard key.
    OUTPUTS: ClassVar[Mapping[str, str]] = MappingProxyType({})
    #: The params shown by ``repr`` (``None``: all of them).
    REPR_PARAMS: ClassVar[tuple[str, ...] | None] = None

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        sealed = [m for m in _SEALED if m in cls.__dict__]
        if sealed:
            raise TypeError(
                f"{cls.__name__} overrides {', '.join(sealed)}: a skill implements "
                "on_setup/initialise/update/terminate only"
            )
        params = cls.Params
        if not (isinstance(params, type) and dataclasses.is_dataclass(params)):
            raise TypeError(f"{cls.__name__}.Params must be a dataclass")
        if not params.__dataclass_params__.frozen:  # type: ignore[attr-defined]
            raise TypeError(f"{cls.__name__}.Params must be frozen")
        config = getattr(params, "__pydantic_config__", None)
        if not isinstance(config, Mapping) or config.get("extra") != "forbid":
            raise TypeError(
                f"{cls.__name__}.Params must set __pydantic_config__ = SPEC_CONFIG "
                "so unknown params are rejected"
            )
        both = set(cls.INPUTS) & set(cls.OUTPUTS)
        if both:
            raise TypeError(
                f"{cls.__name__} declares {sorted(both)} as input and output; "
                "an output port can also be read, declare it once as an output"
            )
        for key in (*cls.INPUTS.values(), *cls.OUTPUTS.values()):
            if not is_valid_key(key):
                raise InvalidKeyError(key)
        if cls.REPR_PARAMS is not None:
            fields = {f.name for f in dataclasses.fields(params)}
            unknown = [n for n in cls.REPR_PARAMS if n not in fields]
            if unknown:
                raise TypeError(f"{cls.__name__}.REPR_PARAMS names {unknown}")

    def __init__(
        self,
        *,
        name: str | None = None,
        params: P | None = None,
        inputs: Mapping[str, str] | None = None,
        outputs: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name=name if name is not None else type(self).__name__.lower())
        if params is None:
            try:
                params = typing.cast(P, self.Params())
            except TypeError as exc:
                raise TypeError(
                    f"{type(self).__name__} needs params: {self.Params.__name__}(...)"
                ) from exc
        if not isinstance(params, self.Params):
            raise TypeError(
                f"{type(self).__name__} takes params of type {self.Params.__name__}, "
                f"got {type(params).__name__}"
            )
        self.params: P = params
        self._inputs = _resolve_ports(type(self), "input", self.INPUTS, inputs)
        self._outputs = _resolve_ports(type(self), "output", self.OUTPUTS, outputs)
        self._blackboard = self.attach_blackboard_client(name=self.name)
        for port, key in self._inputs.items():
            self._blackboard.register_key(
                key=port, access=Access.READ, remap_to="/" + key
            )
        for port, key in self._outputs.items():
            self._blackboard.register_key(
                key=port, access=Access.WRITE, remap_to="/" + key
            )
        # Every skill reports its failures on the blackboard too (keys.FAILURE),
        # so a tree can branch on why something failed (failed_with, recover).
        self._blackboard.register_key(
            key=_FAILURE_PORT, access=Access.WRITE, remap_to="/" + FAILURE
        )
        self._context: SkillContext | None = None
        self._failure: Failure | None = None
        self._entries = 0

    # ------------------------------------------------------------------ setup

    @final
    def setup(self, **kwargs: Any) -> None:
        """Take the run's context, then let the subclass verify its handles.

        Args:
            **kwargs: exactly ``context=SkillContext(...)`` (py_trees passes setup
                arguments as keywords).

        Raises:
            SkillSetupError: no context, another keyword, or :meth:`on_setup`
                found a handle missing.
        """
        context = kwargs.pop("context", None)
        if kwargs:
            raise SkillSetupError(
                self.name,
                f"unexpected setup arguments {sorted(kwargs)}; "
                "a skill takes only context=SkillContext(...)",
            )
        if not isinstance(context, SkillContext):
            raise SkillSetupError(
                self.name,
                f"setup needs context=SkillContext(...), got {type(context).__name__}",
            )
        self._context = context
        self.on_setup(context)

    def on_setup(self, context: SkillContext) -> None:
        """Take and verify the handles this skill needs (override when needed).

        Args:
            context: the run's context.

        Raises:
            SkillSetupError: a handle, joint, frame or primitive is missing.
        """

    @property
    def context(self) -> SkillContext:
        """The run's context.

        Raises:
            SkillSetupError: ``setup`` has not run.
        """
        if self._context is None:
            raise SkillSetupError(self.name, "used before setup(context=...)")
        return self._context

    # -------------------------------------------------------------- failures

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        """py_trees' tick, counting the entries (the attempt a failure reports)."""
        if self.status != Status.RUNNING:
            self._entries += 1
        yield from super().tick()

    @final
    def fail(
        self,
        reason: FailureReason,
        message: str,
        facts: Mapping[str, Fact] | None = None,
    ) -> Status:
        """Record a typed failure; return its result from ``update``.

        Use as ``return self.fail(FailureReason.MISSED_GRASP, "opening 0.001 m",
        {"opening_m": 0.001})``. The failure is also written to the blackboard
        key :data:`skills.keys.FAILURE`, where ``failed_with`` and ``recover``
        read it.

        Args:
            reason: why the skill failed.
            message: the measured facts, one sentence.
            facts: the same facts as values, units in the names.

        Returns:
            ``Status.FAILURE``.
        """
        self._failure = Failure(
            reason=reason,
            node=node_path(self),
            sim_time_s=self.context.clock.now(),
            message=message,
            facts=dict(facts or {}),
            attempt=max(self._entries, 1),
        )
        self._blackboard.set(_FAILURE_PORT, self._failure, overwrite=True)
        self.feedback_message = f"{reason.value}: {message}"
        return Status.FAILURE

    @property
    def failure(self) -> Failure | None:
        """The failure recorded by the latest :meth:`fail`, or ``None``.

        It is not cleared when the node restarts; the executive accepts it only
        when its ``sim_time_s`` is the tick's time (``executive/trees/failures.py``).
        """
        return self._failure

    # ------------------------------------------------------------ blackboard

    @property
    def inputs(self) -> Mapping[str, str]:
        """Input port -> blackboard key, after the tree's ``in:`` mapping."""
        return MappingProxyType(self._inputs)

    @property
    def outputs(self) -> Mapping[str, str]:
        """Output port -> blackboard key, after the tree's ``out:`` mapping."""
        return MappingProxyType(self._outputs)

    @final
    def read(self, port: str, kind: type[T]) -> T:
        """Read a port's value from the blackboard.

        Args:
            port: an input (or output) port of this skill.
            kind: the class the value must be an instance of.

        Returns:
            The value.

        Raises:
            UnknownPortError: the port is not declared.
            MissingInputError: no node has written the key yet.
            InputTypeError: the value is not a ``kind``.
        """
        key = self._key_of(port, self._inputs | self._outputs, "input")
        try:
            value = self._blackboard.get(port)
        except KeyError:
            raise MissingInputError(self.name, port, key) from None
        if not isinstance(value, kind):
            raise InputTypeError(self.name, port, kind, type(value))
        return value

    def has(self, port: str) -> bool:
        """Return whether a port's blackboard key holds a value.

        Args:
            port: an input or output port of this skill.

        Raises:
            UnknownPortError: the port is not declared.
        """
        self._key_of(port, self._inputs | self._outputs, "input")
        return bool(self._blackboard.exists(port))

    @final
    def write(self, port: str, value: object) -> None:
        """Write a value to an output port's blackboard key.

        Args:
            port: an output port of this skill.
            value: the value; prefer frozen values with read-only arrays.

        Raises:
            UnknownPortError: the port is not an output.
        """
        self._key_of(port, self._outputs, "output")
        self._blackboard.set(port, value, overwrite=True)

    def _key_of(self, port: str, ports: Mapping[str, str], direction: str) -> str:
        if port not in ports:
            raise UnknownPortError(type(self).__name__, port, direction, tuple(ports))
        return ports[port]

    # ------------------------------------------------------------------ repr

    def __repr__(self) -> str:
        names = self.REPR_PARAMS
        if names is None:
            names = tuple(f.name for f in dataclasses.fields(self.Params))
        shown = [f"name={self.name!r}"]
        shown += [f"{n}={getattr(self.params, n)!r}" for n in names]
        return f"{type(self).__name__}({', '.join(shown)})"


def _resolve_ports(
    cls: type[Skill[Any]],
    direction: str,
    declared: Mapping[str, str],
    overrides: Mapping[str, str] | None,
) -> dict[str, str]:
    ports = dict(declared)
    for port, key in (overrides or {}).items():
        if port not in declared:
            raise UnknownPortError(cls.__name__, port, direction, tuple(declared))
        if not is_valid_key(key):
            raise InvalidKeyError(key)
        ports[port] = key
    return ports
