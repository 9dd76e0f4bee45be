"""skills/sequenced.py: phases in order, failures with the phase's reason, preemption.

Scripted phases on a fake server check the template; one sequenced skill on the
real robot checks the same in lockstep with the Sim.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, cast

import pytest
from py_trees.common import Status

from executive.trial.rig import Rig
from skills.context import RobotHandles
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.sequenced import SequencedSkill
from skills.skill import NoParams
from skills.steps import RUNNING, CheckStep, GoalStep, Step, StepStatus, WaitStep
from tests.skills.fake_robot import FakeHSR, FakeServer, fake_robot
from tests.skills.fakes import FakeClock, make_context
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    preempt_while_moving,
)
from world.wholebody.goals import ArmConfigurationGoal

R, S, F, INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID


class ScriptedStep(Step):
    """Running for ``polls - 1`` polls, then done (or failed with ``fail``)."""

    def __init__(
        self,
        name: str,
        log: list[str],
        *,
        polls: int = 1,
        fail: tuple[FailureReason, str] | None = None,
    ) -> None:
        super().__init__(name)
        self._log = log
        self._polls = polls
        self._fail = fail
        self._left = polls

    def start(self, robot: RobotHandles, now_s: float) -> None:
        self._log.append(f"start {self.name} @{now_s:g}")
        self._left = self._polls

    def poll(self, robot: RobotHandles, now_s: float) -> StepStatus:
        self._log.append(f"poll {self.name} @{now_s:g}")
        self._left -= 1
        if self._left > 0:
            return RUNNING
        if self._fail is not None:
            reason, message = self._fail
            return StepStatus(failure=reason, message=f"{self.name}: {message}")
        return StepStatus(done=True, message=f"{self.name}: ok")


class Phases(SequencedSkill[NoParams]):
    """A sequenced skill whose phases a test writes; counts its plans."""

    def __init__(self, steps: Sequence[Step], **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.steps = list(steps)
        self.plans = 0

    def plan(self) -> Sequence[Step]:
        self.plans += 1
        return self.steps


def _ready(
    skill: Phases, clock: FakeClock, server: FakeServer | None = None
) -> tuple[Phases, RobotHandles]:
    robot = fake_robot(server)
    context = make_context(clock)
    skill.setup(context=type(context)(clock=clock, rng=context.rng, robot=robot))
    return skill, robot


def _tick(skill: Phases, clock: FakeClock) -> Status:
    skill.tick_once()
    clock.advance(0.1)
    return skill.status


def test_phases_run_in_order_each_polled_from_the_tick_after_it_started() -> None:
    log: list[str] = []
    clock = FakeClock()
    skill, _ = _ready(
        Phases(
            [
                ScriptedStep("a", log),
                ScriptedStep("b", log, polls=2),
                ScriptedStep("c", log),
            ]
        ),
        clock,
    )
    # tick 1 @0.0: initialise starts a; poll a -> done; start b   -> R (phase b)
    # tick 2 @0.1: poll b -> running                              -> R (phase b)
    # tick 3 @0.2: poll b -> done; start c                        -> R (phase c)
    # tick 4 @0.3: poll c -> done                                 -> S
    expected = [(R, "b"), (R, "b"), (R, "c"), (S, "")]
    got = []
    for _ in expected:
        status = _tick(skill, clock)
        got.append((status, skill.phase))
    assert got == expected
    assert log == [
        "start a @0",
        "poll a @0",
        "start b @0",
        "poll b @0.1",
        "poll b @0.2",
        "start c @0.2",
        "poll c @0.3",
    ]
    assert skill.feedback_message == "done"
    assert skill.failure is None


def test_feedback_names_the_running_phase() -> None:
    log: list[str] = []
    clock = FakeClock()
    skill, _ = _ready(Phases([ScriptedStep("approach", log, polls=3)]), clock)
    assert _tick(skill, clock) == R
    assert skill.feedback_message == "approach"
    assert skill.phase == "approach"


def test_a_failed_phase_fails_the_skill_with_its_reason_and_message() -> None:
    log: list[str] = []
    clock = FakeClock(4.0)
    server = FakeServer()
    skill, robot = _ready(
        Phases(
            [
                ScriptedStep("a", log),
                ScriptedStep(
                    "b",
                    log,
                    polls=2,
                    fail=(FailureReason.TRACKING_ERROR, "0.09 m behind the plan"),
                ),
                ScriptedStep("c", log),
            ],
            name="grasp",
        ),
        clock,
        server,
    )
    # tick 1 @4.0: a done, start b -> R; tick 2 @4.1: b running -> R;
    # tick 3 @4.2: b fails -> F (c never starts)
    assert [_tick(skill, clock) for _ in range(3)] == [R, R, F]
    failure = skill.failure
    assert failure is not None
    assert failure.reason is FailureReason.TRACKING_ERROR
    assert failure.message == "b: 0.09 m behind the plan"
    assert failure.node == "grasp"
    assert failure.sim_time_s == pytest.approx(4.2)
    assert skill.feedback_message == "tracking_error: b: 0.09 m behind the plan"
    assert not any("c" in entry for entry in log)
    # A phase that failed by itself leaves nothing to cancel.
    assert server.cancels == 0
    assert cast(FakeHSR, robot.hsr).holds == 0


def test_preemption_cancels_the_goal_and_holds() -> None:
    clock = FakeClock()
    server = FakeServer()
    goal = ArmConfigurationGoal(positions={"arm_flex_joint": -0.5})
    skill, robot = _ready(Phases([GoalStep("reach", lambda: goal)]), clock, server)
    assert _tick(skill, clock) == R
    assert server.goals == [goal]
    skill.stop(INVALID)
    assert server.cancels == 1
    assert cast(FakeHSR, robot.hsr).holds == 1
    assert skill.status == INVALID
    assert skill.phase == ""


def test_stop_after_the_end_cancels_nothing() -> None:
    log: list[str] = []
    clock = FakeClock()
    server = FakeServer()
    skill, robot = _ready(Phases([ScriptedStep("a", log)]), clock, server)
    assert _tick(skill, clock) == S
    skill.stop(INVALID)  # a parent resetting a finished child
    assert server.cancels == 0
    assert cast(FakeHSR, robot.hsr).holds == 0


def test_reentry_plans_again_and_restarts_the_first_phase() -> None:
    log: list[str] = []
    clock = FakeClock()
    skill = Phases([ScriptedStep("a", log, polls=2)])
    tracker = LifecycleTracker(skill)
    _ready(skill, clock)
    assert _tick(skill, clock) == R
    skill.stop(INVALID)
    assert _tick(skill, clock) == R
    assert _tick(skill, clock) == S
    assert skill.plans == 2
    assert log.count("start a @0") == 1
    assert log[-3:] == ["start a @0.1", "poll a @0.1", "poll a @0.2"]
    tracker.assert_valid()
    assert tracker.terminations() == [INVALID, S]


def test_an_empty_plan_succeeds_at_once() -> None:
    clock = FakeClock()
    skill, _ = _ready(Phases([]), clock)
    assert _tick(skill, clock) == S


def test_lifecycle_with_a_tracker() -> None:
    log: list[str] = []
    clock = FakeClock()
    skill = Phases(
        [
            ScriptedStep("a", log, polls=2),
            ScriptedStep("b", log, fail=(FailureReason.SLIP, "lost it")),
        ]
    )
    tracker = LifecycleTracker(skill)
    _ready(skill, clock)
    statuses = [_tick(skill, clock) for _ in range(3)]
    assert statuses == [R, R, F]
    assert _tick(skill, clock) == R  # entered again after FAILURE
    skill.stop(INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [F, INVALID]


def test_a_robot_is_required_before_the_first_tick() -> None:
    with pytest.raises(SkillSetupError, match="needs the robot"):
        Phases([]).setup(context=make_context())


def test_subclasses_may_not_override_the_template() -> None:
    with pytest.raises(TypeError, match="overrides update"):

        class Bad(SequencedSkill[NoParams]):
            def plan(self) -> Sequence[Step]:
                return ()

            def update(self) -> Status:
                return Status.SUCCESS

    with pytest.raises(TypeError, match="overrides terminate"):

        class Bad2(SequencedSkill[NoParams]):
            def plan(self) -> Sequence[Step]:
                return ()

            def terminate(self, new_status: Status) -> None:
                pass


# ---------------------------------------------------------- on the real robot


class OpenReachCheck(SequencedSkill[NoParams]):
    """Open the gripper, move the arm to neutral, then check the opening."""

    def __init__(self, *, min_width_m: float, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.min_width_m = min_width_m

    def plan(self) -> Sequence[Step]:
        hsr = self.robot.hsr
        neutral = dict(hsr.configuration("neutral"))

        def wide_enough() -> str | None:
            width = hsr.gripper_width_m()
            if width < self.min_width_m:
                return f"opening {width:.3f} m < {self.min_width_m:.3f} m"
            return None

        return (
            WaitStep(
                "open",
                hsr.open_gripper,
                until=lambda: hsr.gripper_width_m() > 0.13,
                max_s=2.0,
            ),
            GoalStep(
                "to neutral",
                lambda: ArmConfigurationGoal(positions=neutral, name="neutral"),
            ),
            CheckStep("check", wide_enough, FailureReason.MISSED_GRASP),
        )


def _phases_seen(
    driver: SkillDriver, skill: OpenReachCheck
) -> tuple[Status, list[str]]:
    driver.setup(skill)
    phases = driver.phases(skill, max_s=30.0)
    return driver.statuses[-1], phases


def test_phases_on_the_real_robot(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    status, phases = _phases_seen(driver, OpenReachCheck(min_width_m=0.1))
    assert status == S
    assert phases == ["open", "to neutral", "check"]


def test_a_failed_check_on_the_real_robot_keeps_its_reason(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    skill = OpenReachCheck(min_width_m=0.5, name="impossible")
    status, _ = _phases_seen(driver, skill)
    assert status == F
    failure = assert_fresh_failure(skill, driver.sim.time_s)
    assert failure.reason is FailureReason.MISSED_GRASP
    assert failure.message.startswith("check: opening ")


def test_preemption_on_the_real_robot_cancels_and_leaves_it_safe(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    skill = OpenReachCheck(min_width_m=0.1)
    driver.setup(skill)
    while skill.phase != "to neutral":
        assert driver.tick(skill) == R
    preempt_while_moving(driver, skill)
    assert_left_safe(driver, had_server_goal=True)
