"""The Skill base: params, ports, setup, typed failures, lifecycle, repr."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import py_trees
import pytest
from py_trees.common import Status

from common import SPEC_CONFIG
from skills import (
    Failure,
    FailureReason,
    InputTypeError,
    InvalidKeyError,
    MissingInputError,
    NoParams,
    Skill,
    SkillContext,
    SkillSetupError,
    UnknownPortError,
)
from tests.skills.fakes import FakeClock, make_context
from tests.skills.lifecycle import LifecycleTracker


@dataclass(frozen=True, slots=True, kw_only=True)
class MoveParams:
    __pydantic_config__ = SPEC_CONFIG
    target: str
    speed_mps: float = 0.05
    retries: int = 0


class Move(Skill[MoveParams]):
    """RUNNING for `ticks` updates, then SUCCESS; fails when target == 'wall'."""

    Params = MoveParams
    INPUTS = MappingProxyType({"goal": "target_pose"})
    OUTPUTS = MappingProxyType({"reached": "reached_pose"})
    REPR_PARAMS = ("target", "speed_mps")
    ticks = 2

    def on_setup(self, context: SkillContext) -> None:
        self.handles_checked = True

    def initialise(self) -> None:
        self.left = self.ticks

    def update(self) -> Status:
        if self.params.target == "wall":
            return self.fail(FailureReason.COLLISION, "wrist force 80 N > 40 N")
        self.left -= 1
        if self.left > 0:
            return Status.RUNNING
        self.write("reached", self.read("goal", tuple))
        return Status.SUCCESS


def _ready(skill: Skill, clock: FakeClock | None = None) -> Skill:
    skill.setup(context=make_context(clock))
    return skill


def test_params_default_and_typed() -> None:
    skill = Move(params=MoveParams(target="mug"))
    assert skill.params.target == "mug"
    assert skill.name == "move"
    with pytest.raises(TypeError, match="needs params"):
        Move()
    with pytest.raises(TypeError, match="takes params of type MoveParams"):
        Move(params=NoParams())


def test_repr_shows_the_params_that_matter() -> None:
    skill = Move(name="approach", params=MoveParams(target="mug", retries=3))
    assert repr(skill) == "Move(name='approach', target='mug', speed_mps=0.05)"


def test_setup_requires_a_context() -> None:
    skill = Move(params=MoveParams(target="mug"))
    with pytest.raises(SkillSetupError, match="used before setup"):
        _ = skill.context
    with pytest.raises(SkillSetupError, match="needs context=SkillContext"):
        skill.setup()
    with pytest.raises(SkillSetupError, match="unexpected setup arguments"):
        skill.setup(context=make_context(), timeout=3)
    skill.setup(context=make_context())
    assert skill.handles_checked


def test_ports_are_remapped_and_checked() -> None:
    writer_bb = py_trees.blackboard.Client(name="test")
    writer_bb.register_key("/mug/pose", access=py_trees.common.Access.WRITE)
    writer_bb.set("/mug/pose", (1.0, 2.0, 0.7))
    skill = _ready(
        Move(params=MoveParams(target="mug"), inputs={"goal": "mug/pose"}),
    )
    assert skill.inputs == {"goal": "mug/pose"}
    assert skill.outputs == {"reached": "reached_pose"}
    assert skill.read("goal", tuple) == (1.0, 2.0, 0.7)
    with pytest.raises(InputTypeError, match="holds a tuple, expected float"):
        skill.read("goal", float)
    with pytest.raises(UnknownPortError, match="valid choices: goal, reached"):
        skill.read("pose", tuple)
    with pytest.raises(UnknownPortError, match="no output port 'goal'"):
        skill.write("goal", 1.0)
    skill.write("reached", (0.0, 0.0, 0.0))
    assert py_trees.blackboard.Blackboard.get("/reached_pose") == (0.0, 0.0, 0.0)


def test_missing_input_names_port_and_key() -> None:
    skill = _ready(Move(params=MoveParams(target="mug")))
    assert not skill.has("goal")
    with pytest.raises(
        MissingInputError, match="'goal' from blackboard key 'target_pose'"
    ):
        skill.read("goal", tuple)


def test_bad_port_overrides_are_rejected() -> None:
    with pytest.raises(UnknownPortError, match="no input port 'target'"):
        Move(params=MoveParams(target="mug"), inputs={"target": "x"})
    with pytest.raises(InvalidKeyError, match="Target Pose"):
        Move(params=MoveParams(target="mug"), inputs={"goal": "Target Pose"})


def test_fail_records_a_typed_failure_with_path_and_sim_time() -> None:
    clock = FakeClock(12.5)
    skill = Move(name="push", params=MoveParams(target="wall"))
    root = py_trees.composites.Sequence(name="task", memory=True, children=[skill])
    skill.setup(context=make_context(clock))
    root.tick_once()
    assert skill.status == Status.FAILURE
    assert skill.failure == Failure(
        reason=FailureReason.COLLISION,
        node="task/push",
        sim_time_s=12.5,
        message="wrist force 80 N > 40 N",
    )
    assert skill.feedback_message == "collision: wrist force 80 N > 40 N"


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("def tick(self):\n    yield self", "overrides tick"),
        ("def stop(self, new_status):\n    pass", "overrides stop"),
        ("def setup(self, **kwargs):\n    pass", "overrides setup"),
        ("Params = dict", "Params must be a dataclass"),
        ("INPUTS = {'a': 'x'}\nOUTPUTS = {'a': 'y'}", "as input and output"),
        ("REPR_PARAMS = ('nope',)", "REPR_PARAMS names"),
    ],
)
def test_subclass_contract_is_checked_at_definition(body: str, message: str) -> None:
    source = "class Bad(Skill):\n" + "\n".join(
        "    " + line for line in body.splitlines()
    )
    source += "\n    def update(self):\n        return Status.SUCCESS\n"
    with pytest.raises(TypeError, match=message):
        exec(source, {"Skill": Skill, "Status": Status})


def test_params_must_be_frozen_and_strict() -> None:
    @dataclass
    class Loose:
        x: int = 0

    @dataclass(frozen=True)
    class Lax:
        x: int = 0

    with pytest.raises(TypeError, match="must be frozen"):
        type("A", (Skill,), {"Params": Loose, "update": lambda self: Status.SUCCESS})
    with pytest.raises(TypeError, match="SPEC_CONFIG"):
        type("B", (Skill,), {"Params": Lax, "update": lambda self: Status.SUCCESS})
    with pytest.raises(InvalidKeyError):
        type("C", (Skill,), {"INPUTS": {"a": "Bad Key"}, "update": lambda s: None})


# ------------------------------------------------------------------ lifecycle


def _goal() -> None:
    bb = py_trees.blackboard.Client(name="goal")
    bb.register_key("/target_pose", access=py_trees.common.Access.WRITE)
    bb.set("/target_pose", (1.0, 0.0, 0.7))


def test_lifecycle_success_path() -> None:
    _goal()
    skill = Move(params=MoveParams(target="mug"))
    tracker = LifecycleTracker(skill)
    skill.setup(context=make_context())
    # tick 1: move R; tick 2: move S
    statuses = []
    for _ in range(2):
        skill.tick_once()
        statuses.append(skill.status)
    assert statuses == [Status.RUNNING, Status.SUCCESS]
    tracker.assert_valid()
    assert tracker.count("initialise") == 1
    assert tracker.terminations() == [Status.SUCCESS]


def test_lifecycle_failure_path() -> None:
    skill = Move(params=MoveParams(target="wall"))
    tracker = LifecycleTracker(skill)
    skill.setup(context=make_context())
    skill.tick_once()
    assert skill.status == Status.FAILURE
    tracker.assert_valid()
    assert tracker.terminations() == [Status.FAILURE]


def test_lifecycle_preemption_path() -> None:
    _goal()
    # A selector without memory re-checks its first child every tick; the guard
    # fails on tick 1 (move runs) and succeeds on tick 2, preempting move.
    guard = py_trees.behaviours.StatusQueue(
        name="guard", queue=[Status.FAILURE], eventually=Status.SUCCESS
    )
    skill = Move(params=MoveParams(target="mug"))
    skill.ticks = 5
    root = py_trees.composites.Selector(
        name="root", memory=False, children=[guard, skill]
    )
    tracker = LifecycleTracker(skill)
    skill.setup(context=make_context())
    # tick 1: root R, [F, R]
    root.tick_once()
    assert (root.status, guard.status, skill.status) == (
        Status.RUNNING,
        Status.FAILURE,
        Status.RUNNING,
    )
    # tick 2: root S, [S, I]
    root.tick_once()
    assert (root.status, guard.status, skill.status) == (
        Status.SUCCESS,
        Status.SUCCESS,
        Status.INVALID,
    )
    tracker.assert_valid()
    assert tracker.terminations() == [Status.INVALID]
