"""The whole-body server's goal lifecycle and the executor contract.

Two kinds of test:

* the lifecycle against a scripted executor on a fake robot (no physics): the
  server dispatches by goal type, ends a goal on the executor's ``Finish``, runs
  the safety stop before the step, cancels, counts base travel;
* the real executors on the simulated HSR: each goal type reaches its executor,
  ``start`` refuses impossible goals before moving, and an executor runs on its
  own, without the server.
"""

from __future__ import annotations

import ast
import math
import typing
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pytest

import world.wholebody.server as server_module
from tests.world.test_wholebody import PREGRASP  # the server tests' pregrasp
from world import HSR, HSRKinematics, Sim
from world.errors import WorldError
from world.robot.names import ARM_JOINTS, BASE_JOINTS
from world.robot.readings import BasePose, Wrench
from world.robot.travel import BaseTravel
from world.wholebody.base_pose import BasePoseExecutor
from world.wholebody.configuration import ArmConfigurationExecutor
from world.wholebody.context import ExecutorContext
from world.wholebody.executor import Finish, GoalExecutor
from world.wholebody.follow import FollowMotionExecutor
from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePoseGoal,
    FeedbackLog,
    FollowMotionGoal,
    Goal,
    GoalState,
    MotionOutcome,
)
from world.wholebody.linear_motion import LinearMotion
from world.wholebody.params import WholeBodyParams
from world.wholebody.server import EXECUTORS, WholeBodyServer
from world.wholebody.stall import StallDetector

#: Sums of a handful of float distances: exact up to rounding.
TRAVEL_TOL_M = 1e-12
#: A base goal driven by its executor alone ends this close (its own tolerance).
BASE_GOAL_TOL_M = 0.01
EXECUTOR_MODULES = (
    "executor",
    "context",
    "stall",
    "follow",
    "configuration",
    "base_pose",
)


# ------------------------------------------------------------------ fakes
class FakeSim:
    """Takes the server's registration; the tests call ``update`` themselves."""

    def __init__(self) -> None:
        self.controllers: list[object] = []
        self.reset_hooks: list[typing.Callable[[], None]] = []

    def add_controller(self, controller: object) -> None:
        self.controllers.append(controller)

    def add_reset_hook(self, hook: typing.Callable[[], None]) -> None:
        self.reset_hooks.append(hook)


class FakeHSR:
    """The few readings and commands the server's lifecycle and safety stop use.

    ``bumper_N``, ``wrist_N`` and ``efforts`` are what its sensors read; ``arm``
    and ``pose`` its state; ``commands`` records the arm and base commands.
    """

    def __init__(self) -> None:
        self.time_s = 0.0
        self.pose = BasePose(x_m=0.0, y_m=0.0, yaw_rad=0.0)
        self.arm = np.zeros(len(ARM_JOINTS))
        self.bumper_N = 0.0
        self.wrist_N = np.zeros(3)
        self.efforts = dict.fromkeys(ARM_JOINTS, 0.0)
        self.holds = 0
        self.commands: list[tuple[str, object]] = []

    def joint_limits(self, joint: str) -> tuple[float, float]:
        return (-1.0, 1.0)

    def velocity_limit(self, joint: str) -> float:
        return 1.0

    def base_pose(self) -> BasePose:
        return self.pose

    def joint_positions(self, names: typing.Sequence[str]) -> np.ndarray:
        # Any of the arm and base joints, in the order asked (as HSR gives them).
        known = dict(zip(ARM_JOINTS, self.arm.tolist(), strict=True))
        odometry = (self.pose.x_m, self.pose.y_m, self.pose.yaw_rad)
        known.update(zip(BASE_JOINTS, odometry, strict=True))
        return np.array([known[name] for name in names])

    def wrist_force_N(self) -> np.ndarray:
        return self.wrist_N.copy()

    def wrist_wrench(self) -> Wrench:
        return Wrench(time_s=self.time_s, force_N=self.wrist_N, torque_Nm=np.zeros(3))

    def joint_efforts(self, names: typing.Sequence[str]) -> dict[str, float]:
        return {j: self.efforts[j] for j in names}

    def bumper_force_N(self) -> float:
        return self.bumper_N

    def safety_readings(self, effort_joints: typing.Sequence[str]) -> list[float]:
        efforts = [self.efforts[j] for j in effort_joints]
        return [*self.wrist_N.tolist(), *efforts, self.bumper_N]

    def base_velocity_command(self) -> np.ndarray:
        return np.zeros(3)

    def command_joint_positions(self, positions: dict[str, float]) -> None:
        self.commands.append(("arm", positions))

    def command_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        self.commands.append(("base", (vx, vy, wz)))

    def stop_base(self) -> None:
        self.commands.append(("base", (0.0, 0.0, 0.0)))

    def hold(self) -> None:
        self.holds += 1


@dataclass(frozen=True, slots=True, kw_only=True)
class ScriptedGoal:
    """A goal kind the server does not know: what ``start`` and each ``step`` return.

    ``script[0]`` is start's answer, ``script[k]`` the k-th step's; past the end,
    ``None``. ``calls`` records (method, time_s) of the executor.
    """

    script: tuple[Finish | None, ...] = ()
    calls: list[tuple[str, float]] = field(default_factory=list)


class ScriptedExecutor(GoalExecutor[ScriptedGoal]):
    """Plays a :class:`ScriptedGoal`; its error is the sim time of its last step."""

    def start(self, time_s: float) -> Finish | None:
        self._goal.calls.append(("start", time_s))
        return self._answer()

    def step(self, time_s: float) -> Finish | None:
        self._goal.calls.append(("step", time_s))
        self._feedback(np.zeros(3), np.full(3, time_s))
        self._error = time_s
        return self._answer()

    def _answer(self) -> Finish | None:
        k = len(self._goal.calls) - 1
        return self._goal.script[k] if k < len(self._goal.script) else None


@pytest.fixture
def fake(
    kin: HSRKinematics, monkeypatch: pytest.MonkeyPatch
) -> tuple[FakeSim, FakeHSR, WholeBodyServer]:
    """A server on a fake robot that also knows :class:`ScriptedGoal`."""
    # A new goal kind is one more line in the mapping.
    monkeypatch.setattr(
        server_module, "EXECUTORS", {**EXECUTORS, ScriptedGoal: ScriptedExecutor}
    )
    sim, hsr = FakeSim(), FakeHSR()
    server = WholeBodyServer(sim, hsr, WholeBodyParams(), kin)  # type: ignore[arg-type]
    return sim, hsr, server


def _tick(hsr: FakeHSR, server: WholeBodyServer, n: int = 1) -> None:
    for _ in range(n):
        hsr.time_s = round(hsr.time_s + server.period_s, 9)
        server.update(hsr.time_s)


SUCCESS = Finish(outcome=MotionOutcome.SUCCEEDED, message="done", error_m=0.004)


# ------------------------------------------------------- the lifecycle
def test_every_goal_type_has_its_executor() -> None:
    assert set(EXECUTORS) == set(typing.get_args(Goal))
    assert EXECUTORS[FollowMotionGoal] is FollowMotionExecutor
    assert EXECUTORS[ArmConfigurationGoal] is ArmConfigurationExecutor
    assert EXECUTORS[BasePoseGoal] is BasePoseExecutor


def test_server_registers_itself_and_keeps_no_sim(fake) -> None:
    sim, _hsr, server = fake
    assert sim.controllers == [server]
    assert len(sim.reset_hooks) == 1
    assert not hasattr(server, "_sim")


def test_executor_modules_never_import_the_server() -> None:
    from common import REPO_ROOT

    for name in EXECUTOR_MODULES:
        path = REPO_ROOT / "world" / "wholebody" / f"{name}.py"
        tree = ast.parse(path.read_text())
        imported = {
            node.module
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module
        } | {
            alias.name
            for node in ast.walk(tree)
            if isinstance(node, ast.Import)
            for alias in node.names
        }
        assert "world.wholebody.server" not in imported, name


def test_a_new_goal_kind_runs_to_its_finish(fake) -> None:
    _sim, hsr, server = fake
    goal = ScriptedGoal(script=(None, None, None, SUCCESS))
    server.send_goal(goal)
    assert server.state is GoalState.ACTIVE
    assert goal.calls == [("start", 0.0)]
    _tick(hsr, server, 2)
    assert server.state is GoalState.ACTIVE
    assert server.feedback is not None
    assert server.feedback.executed_world[0] == pytest.approx(2 * server.period_s)
    _tick(hsr, server)
    assert server.state is GoalState.DONE
    assert [c[0] for c in goal.calls] == ["start", "step", "step", "step"]
    result = server.result
    assert result is not None
    assert (result.outcome, result.message, result.error_m) == (
        MotionOutcome.SUCCEEDED,
        "done",
        0.004,
    )
    assert result.time_s == hsr.time_s
    assert result.feedback == server.feedback_history
    assert len(result.feedback) == 3
    assert hsr.holds == 1  # the server holds the robot, once
    _tick(hsr, server, 3)  # a finished goal is not stepped again
    assert len(goal.calls) == 4


def test_start_can_finish_the_goal_at_once(fake) -> None:
    _sim, hsr, server = fake
    refused = Finish(outcome=MotionOutcome.UNREACHABLE, message="no", error_m=0.5)
    goal = ScriptedGoal(script=(refused,))
    server.send_goal(goal)
    assert server.state is GoalState.DONE
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.UNREACHABLE
    assert server.result.error_m == 0.5
    assert server.result.feedback == ()
    assert hsr.holds == 1
    _tick(hsr, server, 2)
    assert goal.calls == [("start", 0.0)]


def test_cancel_preempts_with_the_executors_latest_error(fake) -> None:
    _sim, hsr, server = fake
    goal = ScriptedGoal()
    server.send_goal(goal)
    _tick(hsr, server, 3)
    server.cancel()
    assert server.state is GoalState.DONE
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.PREEMPTED
    assert server.result.error_m == pytest.approx(3 * server.period_s)
    assert hsr.holds == 1
    server.cancel()  # no-op once done
    _tick(hsr, server)
    assert hsr.holds == 1
    assert len(goal.calls) == 4


def test_a_new_goal_preempts_the_running_one(fake) -> None:
    _sim, hsr, server = fake
    first, second = ScriptedGoal(), ScriptedGoal()
    server.send_goal(first)
    _tick(hsr, server, 2)
    server.send_goal(second)
    assert hsr.holds == 1  # the first was cancelled
    assert server.goal is second
    assert server.result is None
    assert server.feedback_history == ()  # history is per goal
    _tick(hsr, server, 2)
    assert [c[0] for c in first.calls] == ["start", "step", "step"]
    assert [c[0] for c in second.calls] == ["start", "step", "step"]


def test_safety_stop_comes_before_the_step(fake) -> None:
    _sim, hsr, server = fake
    goal = ScriptedGoal()
    server.send_goal(goal)
    _tick(hsr, server, 2)
    hsr.bumper_N = server.params.safety.moving.bumper_force_N + 1.0
    _tick(hsr, server)
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.COLLISION
    assert "base bumper" in server.result.message
    assert server.result.error_m == pytest.approx(2 * server.period_s)
    assert len(goal.calls) == 3  # start and two steps: not the third


@pytest.mark.parametrize(
    ("sense", "says"),
    [
        ("wrist", "wrist force changed"),
        ("arm_lift_joint", "arm lift effort"),
        ("arm_flex_joint", "shoulder effort"),
    ],
)
def test_each_sense_trips_the_stop_above_its_limit(fake, sense: str, says: str) -> None:
    _sim, hsr, server = fake
    limits = server.params.safety.moving
    limit = {
        "wrist": limits.wrist_force_N,
        "arm_lift_joint": limits.lift_effort_N,
        "arm_flex_joint": limits.flex_effort_Nm,
    }[sense]
    hsr.wrist_N = np.array([0.0, 0.0, -10.3])  # the hand's weight at the goal's start
    server.send_goal(ScriptedGoal())

    def sense_now(value: float) -> None:
        if sense == "wrist":
            hsr.wrist_N = np.array([0.0, value, -10.3])
        else:
            hsr.efforts[sense] = -value  # either direction

    sense_now(0.9 * limit)
    _tick(hsr, server, 2)
    assert server.state is GoalState.ACTIVE  # below its limit
    sense_now(1.1 * limit)
    _tick(hsr, server)
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.COLLISION
    assert says in server.result.message


def test_configuration_goals_have_their_own_limits(fake) -> None:
    _sim, hsr, server = fake
    safety = server.params.safety
    assert safety.configuration.lift_effort_N > safety.moving.lift_effort_N
    # A configuration swing's effort that would stop a hand motion does not.
    hsr.efforts["arm_lift_joint"] = 0.5 * (
        safety.moving.lift_effort_N + safety.configuration.lift_effort_N
    )
    server.send_goal(ArmConfigurationGoal(positions=PREGRASP))
    _tick(hsr, server, 3)
    assert server.result is None or server.result.outcome is not MotionOutcome.COLLISION
    server.send_goal(ScriptedGoal())
    _tick(hsr, server)
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.COLLISION


def test_after_a_stop_the_robot_eases_back_to_before_the_contact(fake) -> None:
    _sim, hsr, server = fake
    safety = server.params.safety
    back_periods = round(safety.ease_back_s / server.period_s)
    server.send_goal(ScriptedGoal())
    for k in range(back_periods + 5):  # the arm and the base move on
        hsr.arm = np.full(len(ARM_JOINTS), 0.01 * k)
        hsr.pose = BasePose(x_m=0.001 * k, y_m=0.0, yaw_rad=0.0)
        _tick(hsr, server)
    hsr.bumper_N = 100.0
    hsr.commands.clear()
    _tick(hsr, server)
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.COLLISION
    kind, arm = hsr.commands[0]
    assert kind == "arm"
    # Back to the pose ease_back_s before the stop: not the pose of impact.
    expected = hsr.arm - 0.01 * back_periods
    np.testing.assert_allclose(list(arm.values()), expected, atol=0.0105)
    assert max(arm.values()) < hsr.arm[0] - 0.01
    _tick(hsr, server)
    kind, (vx, _vy, _wz) = hsr.commands[-1]
    assert kind == "base" and vx < 0.0  # backing off, slowly
    assert abs(vx) <= safety.ease_speed_mps + 1e-12
    holds = hsr.holds
    _tick(hsr, server, round(safety.ease_max_s / server.period_s) + 1)
    assert hsr.holds == holds + 1  # then it holds, at the latest after ease_max_s


def test_base_travel_is_summed_each_period(fake) -> None:
    _sim, hsr, server = fake
    hsr.pose = BasePose(x_m=1.0, y_m=1.0, yaw_rad=0.0)
    server.send_goal(ScriptedGoal(script=(None, None, None, SUCCESS)))
    path = [(1.3, 1.0, 0.5), (1.3, 1.4, 1.0), (1.3, 1.4, 2.0)]  # 0.3 + 0.4 + a turn
    for x, y, yaw in path:
        hsr.pose = BasePose(x_m=x, y_m=y, yaw_rad=yaw)
        _tick(hsr, server)
    assert server.result is not None
    assert server.result.base_travel_m == pytest.approx(0.7, abs=TRAVEL_TOL_M)


def test_unknown_goal_type_is_refused_and_the_goal_keeps_running(fake) -> None:
    _sim, hsr, server = fake
    running = ScriptedGoal()
    server.send_goal(running)
    with pytest.raises(WorldError, match="FollowMotionGoal"):
        server.send_goal(object())  # type: ignore[arg-type]
    assert server.state is GoalState.ACTIVE
    assert server.goal is running
    assert hsr.holds == 0


def test_configuration_naming_a_base_joint_raises_before_preempting(fake) -> None:
    _sim, hsr, server = fake
    running = ScriptedGoal()
    server.send_goal(running)
    bad = ArmConfigurationGoal(positions={"odom_x": 0.3}, name="drive")
    with pytest.raises(WorldError, match=r"cannot move.*arm_lift_joint"):
        server.send_goal(bad)
    assert server.goal is running
    assert server.state is GoalState.ACTIVE
    assert hsr.holds == 0  # not even cancelled


def test_reset_forgets_the_goal(fake) -> None:
    sim, hsr, server = fake
    server.send_goal(ScriptedGoal())
    _tick(hsr, server)
    sim.reset_hooks[0]()
    assert server.state is GoalState.IDLE
    assert server.goal is None
    assert server.result is None
    assert server.feedback is None
    server.cancel()  # idle: nothing to cancel
    assert hsr.holds == 0


# ----------------------------------------------------------- the pieces
def test_stall_needs_a_whole_window_without_progress() -> None:
    stall = StallDetector(window_s=1.0, min_progress=0.01)
    times = np.round(np.arange(0.0, 1.0, 0.1), 9)
    assert not any(stall.stalled(float(t), 0.5) for t in times)  # window not full
    assert stall.stalled(1.0, 0.5)  # a full window, no progress


def test_stall_progress_over_the_window_is_not_a_stall() -> None:
    stall = StallDetector(window_s=1.0, min_progress=0.01)
    for k in range(30):
        t = round(0.1 * k, 9)
        assert not stall.stalled(t, 1.0 - 0.02 * t), t  # 2 cm/s > 1 cm per window
    # Progress stops: stalled once the window holds no more than 1 cm of it.
    results = [stall.stalled(round(3.0 + 0.1 * k, 9), 0.94) for k in range(1, 12)]
    assert not results[0]
    assert results[-1]


def test_stall_rejects_a_non_positive_window() -> None:
    with pytest.raises(ValueError, match="positive"):
        StallDetector(window_s=0.0, min_progress=0.01)
    with pytest.raises(ValueError, match="positive"):
        StallDetector(window_s=1.0, min_progress=-1.0)


def test_base_travel_sums_the_xy_polyline() -> None:
    travel = BaseTravel()
    travel.update(BasePose(x_m=5.0, y_m=5.0, yaw_rad=0.0))  # before a reset: no step
    assert travel.distance_m == 0.0
    travel.reset(BasePose(x_m=0.0, y_m=0.0, yaw_rad=0.0))
    for x, y, yaw in [(3.0, 4.0, 0.0), (3.0, 4.0, 3.0), (3.0, 0.0, 3.0)]:
        travel.update(BasePose(x_m=x, y_m=y, yaw_rad=yaw))
    assert travel.distance_m == pytest.approx(9.0, abs=TRAVEL_TOL_M)
    travel.reset(BasePose(x_m=3.0, y_m=0.0, yaw_rad=0.0))
    assert travel.distance_m == 0.0


# ------------------------------------------------ the real executors
@pytest.fixture(scope="module")
def robot() -> Iterator[tuple[Sim, HSR, ExecutorContext]]:
    sim = Sim.load("dining_table", "noodle_box")
    hsr = HSR(sim)
    yield sim, hsr, ExecutorContext.for_robot(hsr, hsr.spec.wholebody, HSRKinematics())
    sim.close()


def test_server_dispatches_each_goal_type_to_its_executor(
    robot, monkeypatch: pytest.MonkeyPatch
) -> None:
    sim, hsr, _context = robot
    built: list[GoalExecutor[typing.Any]] = []

    def spy(cls: type[GoalExecutor[typing.Any]]) -> server_module.ExecutorFactory:
        def factory(
            context: ExecutorContext, goal: object, feedback: FeedbackLog
        ) -> GoalExecutor[typing.Any]:
            built.append(cls(context, goal, feedback))
            return built[-1]

        return factory

    monkeypatch.setattr(
        server_module, "EXECUTORS", {g: spy(c) for g, c in EXECUTORS.items()}
    )
    server = WholeBodyServer(sim, hsr)
    try:
        sim.reset(0)

        def follow() -> Goal:  # 5 cm above wherever the grasp point is by then
            here = server.grasp_point_world()
            return FollowMotionGoal(
                motion=LinearMotion(),
                goal_world=here + np.array([0.0, 0.0, 0.05]),
                duration_s=2.0,
            )

        goals: list[tuple[typing.Callable[[], Goal], type]] = [
            (lambda: BasePoseGoal(x_m=-0.05, y_m=0.0, yaw_rad=0.0), BasePoseExecutor),
            (
                lambda: ArmConfigurationGoal(positions=PREGRASP, name="pregrasp"),
                ArmConfigurationExecutor,
            ),
            (follow, FollowMotionExecutor),
        ]
        for make_goal, kind in goals:
            goal = make_goal()
            server.send_goal(goal)
            sim.advance(0.1)
            assert type(built[-1]) is kind
            assert built[-1].goal is goal
            assert server.state is GoalState.ACTIVE, server.result
            assert len(server.feedback_history) == round(0.1 / server.period_s)
            server.cancel()
        assert len(built) == len(goals)
    finally:
        sim.remove_controller(server)


def test_follow_start_refuses_an_unreachable_goal_before_moving(robot) -> None:
    sim, hsr, context = robot
    sim.reset(0)
    feedback = FeedbackLog()
    goal = FollowMotionGoal(
        motion=LinearMotion(), goal_world=np.array([0.5, 0.078, 2.0]), duration_s=4.0
    )
    executor = FollowMotionExecutor(context, goal, feedback)
    finish = executor.start(hsr.time_s)
    assert finish is not None
    assert finish.outcome is MotionOutcome.UNREACHABLE
    assert "not reachable" in finish.message
    assert finish.error_m == executor.error_m
    here = context.grasp_point(context.positions())[0][:3, 3]
    assert finish.error_m == pytest.approx(
        float(np.linalg.norm(goal.goal_world - here))
    )
    assert len(feedback) == 0
    assert np.all(hsr.base_velocity_command() == 0.0)


def test_configuration_start_refuses_targets_outside_the_limits(robot) -> None:
    sim, hsr, context = robot
    sim.reset(0)
    feedback = FeedbackLog()
    goal = ArmConfigurationGoal(
        positions={"arm_lift_joint": 0.9, "arm_flex_joint": -0.5}, name="too-high"
    )
    executor = ArmConfigurationExecutor(context, goal, feedback)
    finish = executor.start(hsr.time_s)
    assert finish is not None
    assert finish.outcome is MotionOutcome.JOINT_LIMIT
    assert "arm_lift_joint" in finish.message
    assert "arm_flex_joint" not in finish.message
    assert math.isinf(finish.error_m)
    assert len(feedback) == 0


def test_an_executor_runs_on_its_own(robot) -> None:
    # No server: the test plays the server's part, one step per control period.
    sim, hsr, context = robot
    sim.reset(0)
    feedback = FeedbackLog()
    goal = BasePoseGoal(x_m=-0.1, y_m=0.05, yaw_rad=0.0)
    executor = BasePoseExecutor(context, goal, feedback)
    assert executor.start(hsr.time_s) is None
    steps = sim.steps_for(context.params.period_s)
    finish = None
    for k in range(round(goal.timeout_s / context.params.period_s)):
        finish = executor.step(sim.time_s)
        assert len(feedback) == k + 1  # one feedback per step
        if finish is not None:
            break
        sim.step(steps)
    hsr.hold()
    assert finish is not None
    assert finish.outcome is MotionOutcome.SUCCEEDED, finish.message
    pose = hsr.base_pose()
    assert math.hypot(pose.x_m + 0.1, pose.y_m - 0.05) < BASE_GOAL_TOL_M
    assert finish.error_m == executor.error_m < BASE_GOAL_TOL_M
