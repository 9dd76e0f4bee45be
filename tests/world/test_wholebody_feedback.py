"""The whole-body server's feedback, logged per period and made on read.

``FeedbackLog`` keeps each control period's numbers and makes the
``MotionFeedback`` values when they are read; an arm configuration goal logs its
joint reading and the grasp point is located on read. These tests check that
what is read is what the period sensed: the grasp point of each period, recorded
beside the server by a controller that reads it right after the server's update,
equals the feedback's bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from tests.world.test_wholebody import PREGRASP  # the server tests' pregrasp
from world import HSR, Sim
from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePoseGoal,
    FeedbackLog,
    FollowMotionGoal,
    GoalState,
    MotionFeedback,
)
from world.wholebody.linear_motion import LinearMotion
from world.wholebody.server import WholeBodyServer


class _Witness:
    """A controller at the server's rate, registered after it: reads what it did."""

    def __init__(self, server: WholeBodyServer, hsr: HSR) -> None:
        self.period_s = server.period_s
        self._server = server
        self._hsr = hsr
        self.points: list[np.ndarray] = []
        self.commands: list[np.ndarray] = []
        self.times: list[float] = []

    def update(self, time_s: float) -> None:
        del time_s
        if self._server.state is GoalState.ACTIVE or len(self.points) < len(
            self._server.feedback_history
        ):
            self.points.append(self._server.grasp_point_world())
            self.commands.append(self._hsr.base_velocity_command())
            self.times.append(self._hsr.time_s)


@pytest.fixture
def robot() -> Iterator[tuple[Sim, HSR, WholeBodyServer]]:
    sim = Sim.load("dining_table", "noodle_box")
    hsr = HSR(sim)
    server = WholeBodyServer(sim, hsr)
    sim.reset(0)
    yield sim, hsr, server
    sim.close()


def _run(sim: Sim, server: WholeBodyServer, goal: object, witness: _Witness) -> None:
    server.send_goal(goal)  # type: ignore[arg-type]
    sim.add_controller(witness)
    while server.state is GoalState.ACTIVE:
        sim.advance(server.period_s)
    sim.remove_controller(witness)


def test_a_configuration_goals_feedback_is_the_grasp_point_of_each_period(
    robot,
) -> None:
    sim, hsr, server = robot
    witness = _Witness(server, hsr)
    _run(sim, server, ArmConfigurationGoal(positions=PREGRASP), witness)
    result = server.result
    assert result is not None and result.succeeded
    feedback = result.feedback
    assert len(feedback) > 20
    # The witness runs after the server in the same period: the same joints.
    points = np.array(witness.points[: len(feedback)])
    assert np.array_equal(np.array([f.executed_world for f in feedback]), points)
    assert np.array_equal(np.array([f.planned_world for f in feedback]), points)
    assert [f.time_s for f in feedback] == witness.times[: len(feedback)]
    assert all(f.m_cap == 1.0 and math.isnan(f.sigma_min) for f in feedback)
    # The arm moved: the points are not one point repeated.
    assert np.linalg.norm(points[-1] - points[0]) > 0.05


def test_a_follow_goals_feedback_holds_each_periods_readings(robot) -> None:
    sim, hsr, server = robot
    _run(sim, server, ArmConfigurationGoal(positions=PREGRASP), _Witness(server, hsr))
    start = server.grasp_point_world()
    goal = FollowMotionGoal(
        motion=LinearMotion(),
        goal_world=start + np.array([0.1, 0.0, -0.05]),
        duration_s=2.0,
    )
    witness = _Witness(server, hsr)
    _run(sim, server, goal, witness)
    result = server.result
    assert result is not None and result.succeeded, result
    feedback = result.feedback
    n = len(feedback)
    # The witness reads after the server's update, before the physics steps.
    executed = np.array([f.executed_world for f in feedback])
    assert np.array_equal(executed, np.array(witness.points[:n]))
    assert np.array_equal(
        np.array([f.base_velocity for f in feedback]), np.array(witness.commands[:n])
    )
    assert np.linalg.norm(executed[-1] - goal.goal_world) < goal.tolerance_m


def test_reads_give_the_same_objects_and_later_periods_extend_them(robot) -> None:
    sim, _hsr, server = robot
    server.send_goal(BasePoseGoal(x_m=-0.1, y_m=0.0, yaw_rad=0.0))
    assert server.feedback is None
    sim.advance(3 * server.period_s)
    first = server.feedback_history
    assert len(first) == 3
    assert server.feedback is first[-1]
    sim.advance(2 * server.period_s)
    again = server.feedback_history
    assert len(again) == 5
    assert again[:3] == first  # the same objects, not rebuilt
    assert all(a is b for a, b in zip(again, first, strict=False))
    server.cancel()
    result = server.result
    assert result is not None
    assert result.feedback[:5] == again


def test_the_log_copies_the_positions_it_is_given() -> None:
    log = FeedbackLog()
    planned, executed, velocity = np.zeros(3), np.ones(3), np.array([0.1, 0.0, 0.0])
    log.append(1.0, planned, executed, 0.5, 0.2, velocity, 0.7)
    planned[:] = 9.0
    executed[:] = 9.0
    made = log.last()
    assert isinstance(made, MotionFeedback)
    assert made.planned_world.tolist() == [0.0, 0.0, 0.0]
    assert made.executed_world.tolist() == [1.0, 1.0, 1.0]
    assert (made.time_s, made.m_cap, made.sigma_min, made.phase) == (1.0, 0.5, 0.2, 0.7)
    assert math.isnan(made.cross_track_m)
    assert len(log) == 1
    assert log.entries() == (made,)
    assert FeedbackLog().last() is None
