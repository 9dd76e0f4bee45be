"""skills/steps.py: GoalStep, WaitStep and CheckStep, on fakes and on the real robot."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
import pytest

from executive.trial.rig import Rig
from skills.failure import FailureReason
from skills.steps import RUNNING, CheckStep, GoalStep, StepStatus, WaitStep
from tests.skills.fake_robot import FakeServer, fake_robot
from tests.skills.robot_rig import TICK_S, SkillDriver
from world.wholebody.goals import (
    ArmConfigurationGoal,
    GoalState,
    MotionOutcome,
)

#: Arm joints reach a configuration goal within its tolerance (the goal's own
#: 0.01 rad) plus the settling after success [rad or m].
JOINT_TOL = 0.012
#: Every failed server outcome and the reason a skill reports for it
#: (docs/failures.md; a preemption the skill did not ask for is a controller error).
OUTCOME_REASONS = {
    MotionOutcome.COLLISION: FailureReason.COLLISION,
    MotionOutcome.TIMEOUT: FailureReason.TIMEOUT,
    MotionOutcome.TRACKING_ERROR: FailureReason.TRACKING_ERROR,
    MotionOutcome.JOINT_LIMIT: FailureReason.JOINT_LIMIT,
    MotionOutcome.UNREACHABLE: FailureReason.UNREACHABLE,
    MotionOutcome.PREEMPTED: FailureReason.CONTROLLER_ERROR,
}


def _goal() -> ArmConfigurationGoal:
    return ArmConfigurationGoal(positions={"arm_flex_joint": -0.3}, name="test")


# ------------------------------------------------------------------ StepStatus


def test_step_status_running_is_neither_done_nor_failed() -> None:
    assert RUNNING.running
    assert not StepStatus(done=True).running
    assert not StepStatus(failure=FailureReason.SLIP).running


# -------------------------------------------------------------------- GoalStep


def test_goal_step_builds_its_goal_when_it_starts() -> None:
    made: list[ArmConfigurationGoal] = []

    def make() -> ArmConfigurationGoal:
        made.append(_goal())
        return made[-1]

    robot = fake_robot()
    step = GoalStep("reach", make)
    assert made == [], "the goal must come from the robot's state at start"
    step.start(robot, 0.0)
    server = cast(FakeServer, robot.server)
    assert len(made) == 1
    assert server.goals == made


def test_goal_step_runs_while_active_and_succeeds_with_the_result() -> None:
    robot = fake_robot()
    server = cast(FakeServer, robot.server)
    step = GoalStep("reach", _goal)
    step.start(robot, 0.0)
    assert step.poll(robot, 0.1) == RUNNING
    assert step.poll(robot, 0.2) == RUNNING
    server.finish(MotionOutcome.SUCCEEDED, "reached 'test'")
    status = step.poll(robot, 0.3)
    assert status.done and status.failure is None
    assert status.message == "reach: reached 'test'"


@pytest.mark.parametrize(("outcome", "reason"), list(OUTCOME_REASONS.items()))
def test_goal_step_fails_with_the_outcomes_reason(
    outcome: MotionOutcome, reason: FailureReason
) -> None:
    robot = fake_robot()
    step = GoalStep("approach", _goal)
    step.start(robot, 0.0)
    cast(FakeServer, robot.server).finish(outcome, "what the server measured")
    status = step.poll(robot, 0.1)
    assert not status.done
    assert status.failure is reason
    assert status.message == "approach: what the server measured"


def test_every_failed_outcome_has_a_reason() -> None:
    failed = set(MotionOutcome) - {MotionOutcome.SUCCEEDED}
    assert failed == set(OUTCOME_REASONS)


def test_goal_step_idle_without_result_is_a_controller_error() -> None:
    robot = fake_robot()
    step = GoalStep("reach", _goal)
    step.start(robot, 0.0)
    server = cast(FakeServer, robot.server)
    server.state, server.result = GoalState.IDLE, None  # e.g. a sim reset under it
    status = step.poll(robot, 0.1)
    assert status.failure is FailureReason.CONTROLLER_ERROR
    assert status.message.startswith("reach: ")


# -------------------------------------------------------------------- WaitStep


class Counter:
    def __init__(self) -> None:
        self.calls = 0

    def __call__(self) -> None:
        self.calls += 1


def test_wait_step_commands_once_and_waits_for_max_without_condition() -> None:
    robot = fake_robot()
    command = Counter()
    step = WaitStep("settle", command, max_s=0.5)
    step.start(robot, 2.0)
    assert command.calls == 1
    # elapsed 0.0 .. 0.4: running; 0.5: done (exactly max_s counts).
    for now in (2.0, 2.1, 2.2, 2.3, 2.4):
        assert step.poll(robot, now) == RUNNING, now
    status = step.poll(robot, 2.5)
    assert status.done and status.message == "settle: after 0.50 s"
    assert command.calls == 1


def test_wait_step_condition_counts_only_after_min() -> None:
    robot = fake_robot()
    asked: list[float] = []
    now = [0.0]

    def until() -> bool:
        asked.append(now[0])
        return True

    step = WaitStep("close", lambda: None, until=until, min_s=0.3, max_s=2.0)
    step.start(robot, 0.0)
    for t in (0.0, 0.1, 0.2):
        now[0] = t
        assert step.poll(robot, t) == RUNNING
    assert asked == [], "until must not be asked before min_s"
    now[0] = 0.3
    status = step.poll(robot, 0.3)
    assert status.done and status.message == "close: after 0.30 s"
    assert asked == [0.3]


def test_wait_step_ends_at_max_when_the_condition_never_holds() -> None:
    robot = fake_robot()
    step = WaitStep("open", lambda: None, until=lambda: False, max_s=1.0)
    step.start(robot, 0.0)
    times = np.round(np.arange(0.0, 1.0, TICK_S), 6)
    assert all(step.poll(robot, float(t)) == RUNNING for t in times)
    assert step.poll(robot, 1.0).done


def test_wait_step_restarts_its_clock_on_start() -> None:
    robot = fake_robot()
    command = Counter()
    step = WaitStep("settle", command, max_s=0.5)
    step.start(robot, 0.0)
    assert step.poll(robot, 0.5).done
    step.start(robot, 10.0)
    assert command.calls == 2
    assert step.poll(robot, 10.2) == RUNNING
    assert step.poll(robot, 10.5).done


# ------------------------------------------------------------------- CheckStep


def test_check_step_passes_and_fails_with_its_reason() -> None:
    robot = fake_robot()
    problem: list[str | None] = [None]
    calls = Counter()

    def check() -> str | None:
        calls()
        return problem[0]

    step = CheckStep("verify grip", check, FailureReason.MISSED_GRASP)
    step.start(robot, 0.0)
    assert calls.calls == 0, "start checks nothing"
    status = step.poll(robot, 0.0)
    assert status.done and status.message == "verify grip: ok"
    problem[0] = "gripper closed to 0.2 mm"
    status = step.poll(robot, 0.1)
    assert status.failure is FailureReason.MISSED_GRASP
    assert status.message == "verify grip: gripper closed to 0.2 mm"
    assert calls.calls == 2


# ---------------------------------------------------------- on the real robot


def _poll_until_done(driver: SkillDriver, step: Any, max_s: float) -> StepStatus:
    robot = driver.robot
    step.start(robot, driver.sim.time_s)
    end = driver.sim.time_s + max_s
    while True:
        status = step.poll(robot, driver.sim.time_s)
        if not status.running or driver.sim.time_s > end:
            return cast(StepStatus, status)
        driver.advance(TICK_S)


def test_goal_step_on_the_real_server_reaches_a_configuration(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    target = dict(rig.robot.hsr.configuration("neutral"))
    step = GoalStep(
        "to neutral",
        lambda: ArmConfigurationGoal(positions=target, name="neutral"),
    )
    status = _poll_until_done(driver, step, max_s=15.0)
    assert status.done, status
    here = rig.robot.hsr.joint_state(tuple(target)).positions
    for joint, value in target.items():
        assert here[joint] == pytest.approx(value, abs=JOINT_TOL), joint


def test_goal_step_on_the_real_server_maps_a_joint_limit(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    lower, _upper = rig.robot.hsr.joint_limits("arm_lift_joint")
    step = GoalStep(
        "too low",
        lambda: ArmConfigurationGoal(
            positions={"arm_lift_joint": lower - 0.1}, name="below"
        ),
    )
    status = _poll_until_done(driver, step, max_s=1.0)
    assert status.failure is FailureReason.JOINT_LIMIT
    assert "outside their limits" in status.message
    assert status.message.startswith("too low: ")


def test_wait_step_on_the_real_gripper_ends_when_open(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    hsr = rig.robot.hsr
    width_m = 0.13
    start_s = driver.sim.time_s
    step = WaitStep(
        "open",
        lambda: hsr.command_gripper_width(width_m),
        until=lambda: hsr.gripper_width_m() > 0.95 * width_m,
        max_s=2.0,
    )
    status = _poll_until_done(driver, step, max_s=3.0)
    assert status.done
    assert hsr.gripper_width_m() > 0.95 * width_m
    # The condition, not the time limit, ended it (the gripper opens in < 1 s).
    assert driver.sim.time_s - start_s < 2.0 - TICK_S
