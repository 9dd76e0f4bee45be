"""Scripted skills for executive tests: real Skill subclasses with no robot."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Annotated, Literal

from py_trees.common import Status
from pydantic import Field

from common import SPEC_CONFIG
from executive.trees.registry import SkillRegistry
from skills import FailureReason, Skill

ScriptStep = Literal["running", "success", "failure"]
_STATUS = {"running": Status.RUNNING, "success": Status.SUCCESS}


@dataclass(frozen=True, slots=True, kw_only=True)
class ScriptedParams:
    __pydantic_config__ = SPEC_CONFIG
    #: statuses returned by successive updates (across episodes); the last repeats
    script: tuple[ScriptStep, ...] = ("success",)
    reason: FailureReason = FailureReason.MISSED_GRASP


class Scripted(Skill[ScriptedParams]):
    """Returns the statuses of its script, failing with a typed reason."""

    Params = ScriptedParams

    def __init__(self, **kwargs: object) -> None:
        super().__init__(**kwargs)
        self.updates = 0
        self.terminated: list[Status] = []

    def update(self) -> Status:
        step = self.params.script[min(self.updates, len(self.params.script) - 1)]
        self.updates += 1
        if step == "failure":
            return self.fail(
                self.params.reason, f"scripted failure at update {self.updates}"
            )
        return _STATUS[step]

    def terminate(self, new_status: Status) -> None:
        self.terminated.append(new_status)


class Untyped(Skill):
    """Breaks the contract: returns FAILURE without fail() after a typed failure."""

    def __init__(self, **kwargs: object) -> None:
        super().__init__(**kwargs)
        self.updates = 0

    def update(self) -> Status:
        self.updates += 1
        if self.updates == 1:
            return self.fail(FailureReason.SLIP, "first attempt, typed")
        return Status.FAILURE


@dataclass(frozen=True, slots=True, kw_only=True)
class WaitParams:
    __pydantic_config__ = SPEC_CONFIG
    duration_s: Annotated[float, Field(ge=0.0)]


class Wait(Skill[WaitParams]):
    """RUNNING until duration_s of sim time has passed since entry."""

    Params = WaitParams

    def initialise(self) -> None:
        self.start_s = self.context.clock.now()

    def update(self) -> Status:
        if self.context.clock.now() - self.start_s >= self.params.duration_s - 1e-9:
            return Status.SUCCESS
        return Status.RUNNING


@dataclass(frozen=True, slots=True, kw_only=True)
class WriteParams:
    __pydantic_config__ = SPEC_CONFIG
    value: float = 1.0


class Write(Skill[WriteParams]):
    """Writes params.value to its output port."""

    Params = WriteParams
    OUTPUTS = MappingProxyType({"value": "value"})

    def update(self) -> Status:
        self.write("value", self.params.value)
        return Status.SUCCESS


class Read(Skill):
    """Reads a float from its input port; fails (typed) when it is not there."""

    INPUTS = MappingProxyType({"value": "value"})

    def __init__(self, **kwargs: object) -> None:
        super().__init__(**kwargs)
        self.seen: list[float] = []

    def update(self) -> Status:
        if not self.has("value"):
            return self.fail(FailureReason.NOT_DETECTED, "no value on the blackboard")
        self.seen.append(self.read("value", float))
        return Status.SUCCESS


@dataclass(frozen=True, slots=True, kw_only=True)
class NoisyParams:
    __pydantic_config__ = SPEC_CONFIG
    p_success: Annotated[float, Field(ge=0.0, le=1.0)] = 0.2


class Noisy(Skill[NoisyParams]):
    """Succeeds with probability p_success per tick, drawn from context.rng."""

    Params = NoisyParams
    OUTPUTS = MappingProxyType({"draw": "draw"})

    def update(self) -> Status:
        draw = float(self.context.rng.random())
        self.write("draw", draw)
        if draw < self.params.p_success:
            return Status.SUCCESS
        if draw > 0.9:
            return self.fail(FailureReason.SLIP, f"draw {draw:.3f} > 0.9")
        return Status.RUNNING


STUBS = SkillRegistry(
    {
        "scripted": Scripted,
        "untyped": Untyped,
        "wait": Wait,
        "write": Write,
        "read": Read,
        "noisy": Noisy,
    }
)
