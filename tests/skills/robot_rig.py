"""Driving skills on the real simulated HSR in lockstep with the Sim, for tests.

A :class:`SkillDriver` owns one trial on a rig: it resets the Sim to a seed (or a
fixed placement), builds the :class:`skills.context.SkillContext` with the Sim's
own clock and a seeded generator, sets nodes up, and ticks them like
:class:`executive.runner.Runner` does (tick the node at the current sim time,
then advance the Sim by one tick period while the node is RUNNING).

:func:`assert_left_safe` is the preemption check of STYLE principles 6 and 19:
after ``stop(INVALID)`` the server has no active goal and, within
:data:`SAFE_WITHIN_S` of sim time, the base and the arm are still and stay put.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import py_trees
import pytest
from numpy.typing import NDArray
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from common.errors import ConfigError
from executive.errors import SkillParamsError
from executive.runner import SimClock
from executive.trees.builder import build_tree
from executive.trees.loader import load_tree
from executive.trees.registry import default_registry
from executive.trial.rig import Rig
from skills.context import RobotHandles, SkillContext
from skills.failure import Failure
from skills.keys import TARGET_POSE
from skills.sequenced import SequencedSkill
from skills.skill import Skill
from skills.target import Target
from world import ARM_JOINTS, BASE_JOINTS, ObjectPlacement
from world.wholebody.goals import GoalState, MotionOutcome

#: The rig of the skill tests: the paper's dining table with the noodle box, the
#: object the demonstrations were recorded with (configs/demos/grasp_dining.yaml).
SCENE = "dining_table"
OBJECT = "noodle_box"
#: The runner's default tick period [s] (10 Hz, executive.runner.RunSettings).
TICK_S = 0.1
#: A placement the whole pick-up succeeds from: the demonstrations' own (centre
#: 0.15 m behind the near edge, on the shoulder's line), box square to the robot.
GRASPABLE = ObjectPlacement(x_from_near_edge_m=0.15, y_m=0.078, yaw_rad=0.0)
#: An empty table: the object lies on the floor behind the robot, out of view
#: (the same idea as executive.trial.run's ``empty_table`` fault).
EMPTY_TABLE = ObjectPlacement(x_from_near_edge_m=-1.6, y_m=0.0, yaw_rad=0.0)

#: After preemption the robot must be still within this much sim time [s]
#: (the brief's bound: a hold stops the base without its ramp and the servos
#: hold where they are, so 0.2 s is ample at 0.2 m/s^2 and 1 rad/s^2).
SAFE_WITHIN_S = 0.2
#: "Still": base speed below this [m/s, rad/s]. A held servo oscillates around its
#: set point by well under 1 mm/s; a base still driving moves at 0.02-0.2 m/s.
STILL_BASE_SPEED = 0.005
#: "Still": every arm joint slower than this [m/s, rad/s] (the arm moves at
#: 0.05-1 rad/s while a goal runs).
STILL_JOINT_SPEED = 0.01
#: Once still, the robot holds its pose: base drift over :data:`HOLD_CHECK_S`
#: below this [m] (one servo's steady-state error under the arm's weight).
HOLD_DRIFT_M = 0.003
#: Arm joints drift less than this over :data:`HOLD_CHECK_S` [m or rad].
HOLD_DRIFT_RAD = 0.01
#: How long the hold is watched after the robot is still [s].
HOLD_CHECK_S = 0.5
#: "Moving" before a preemption: something turns faster than this, so the safety
#: check is not vacuous [m/s or rad/s].
MOVING_SPEED = 0.02


@dataclass(frozen=True, slots=True)
class RobotMotion:
    """The robot's speeds now: the fastest base axis and arm joint."""

    base: float  # [m/s or rad/s]
    arm: float  # [m/s or rad/s]

    @property
    def fastest(self) -> float:
        return max(self.base, self.arm)


def robot_motion(robot: RobotHandles) -> RobotMotion:
    """The largest base and arm joint speeds now."""
    base = float(np.max(np.abs(robot.hsr.base_velocity())))
    arm = float(np.max(np.abs(robot.hsr.joint_velocities(ARM_JOINTS))))
    return RobotMotion(base=base, arm=arm)


def robot_pose(robot: RobotHandles) -> NDArray[np.float64]:
    """Base (x, y, yaw) and arm joint positions, (3 + 5,)."""
    base = robot.hsr.joint_positions(BASE_JOINTS)
    arm = robot.hsr.joint_positions(ARM_JOINTS)
    return np.concatenate([base, arm])


class SkillDriver:
    """Ticks nodes on a rig in lockstep with its Sim, like the runner does.

    Args:
        rig: the rig (its Sim is reset here).
        seed: the trial's seed (placement, sensor noise and the context's
            generator).
        placement: a fixed object placement instead of a sampled one.
    """

    def __init__(
        self, rig: Rig, seed: int = 0, placement: ObjectPlacement | None = None
    ) -> None:
        self.rig = rig
        self.sim = rig.sim
        self.robot = rig.robot
        # The noise stream restarts at every reset from the last seed given: give
        # this trial's, or the noise depends on what ran on the rig before.
        rig.robot.hsr.seed_sensing(seed)
        self.reset = rig.sim.reset(seed, placement=placement)
        self.context = SkillContext(
            clock=SimClock(rig.sim), rng=np.random.default_rng(seed), robot=rig.robot
        )
        self.statuses: list[Status] = []

    def setup(self, node: Behaviour) -> Behaviour:
        """Set a node up with this trial's context; returns it."""
        node.setup(context=self.context)
        return node

    def tick(self, node: Behaviour) -> Status:
        """Tick once at the current sim time; advance one period if RUNNING."""
        node.tick_once()
        status = node.status
        self.statuses.append(status)
        if status == Status.RUNNING:
            self.sim.advance(TICK_S)
        return status

    def tick_n(self, node: Behaviour, n: int) -> Status:
        """Tick ``n`` times (or until the node finishes); the last status."""
        status = Status.INVALID
        for _ in range(n):
            status = self.tick(node)
            if status != Status.RUNNING:
                break
        return status

    def run(self, node: Behaviour, *, max_s: float) -> Status:
        """Tick until the node finishes or ``max_s`` of sim time has passed."""
        end_s = self.sim.time_s + max_s
        while True:
            status = self.tick(node)
            if status != Status.RUNNING or self.sim.time_s > end_s:
                return status

    def run_skill(self, skill: Skill[object], *, max_s: float = 40.0) -> Status:
        """Set up and run a fresh skill to its end; fail the test if it runs on."""
        self.setup(skill)
        status = self.run(skill, max_s=max_s)
        assert status != Status.RUNNING, (
            f"{skill!r} still running after {max_s} s: {skill.feedback_message}"
        )
        return status

    def phases(self, skill: SequencedSkill[object], *, max_s: float) -> list[str]:
        """Tick a set-up sequenced skill to its end; the phases it went through.

        Fails the test if the skill still runs after ``max_s`` of sim time.
        """
        seen: list[str] = []
        end_s = self.sim.time_s + max_s
        while self.sim.time_s < end_s:
            status = self.tick(skill)
            if skill.phase and (not seen or seen[-1] != skill.phase):
                seen.append(skill.phase)
            if status != Status.RUNNING:
                return seen
        raise AssertionError(f"{skill!r} still running after {max_s} s: {seen}")

    def advance(self, duration_s: float) -> None:
        """Let sim time pass without ticking [s]."""
        self.sim.advance(duration_s)

    def target(self) -> Target:
        """The target on the blackboard (written by detect)."""
        value = py_trees.blackboard.Blackboard.get("/" + TARGET_POSE)
        assert isinstance(value, Target)
        return value

    def object_position(self) -> NDArray[np.float64]:
        """Ground truth (for judging the test only): the object's position [m]."""
        return self.rig.referee.report().object_position_m


def set_target(target: Target) -> None:
    """Put a target on the blackboard as detect would."""
    py_trees.blackboard.Blackboard.set("/" + TARGET_POSE, target)


def assert_fresh_failure(skill: Skill[object], now_s: float) -> Failure:
    """The skill's failure, recorded at ``now_s`` with its own node path."""
    failure = skill.failure
    assert failure is not None, f"{skill!r} failed without a typed failure"
    assert failure.sim_time_s == pytest.approx(now_s)
    assert failure.node == skill.name
    assert failure.message
    assert skill.feedback_message.startswith(failure.reason.value)
    return failure


def assert_left_safe(driver: SkillDriver, *, had_server_goal: bool) -> None:
    """After ``stop(INVALID)``: no active goal, still within 0.2 s, holding.

    Args:
        driver: the trial.
        had_server_goal: a server goal was running at the preemption, so it must
            now be cancelled (outcome ``preempted``).
    """
    server = driver.robot.server
    assert server.state is not GoalState.ACTIVE, "the server goal still runs"
    if had_server_goal:
        assert server.result is not None
        assert server.result.outcome is MotionOutcome.PREEMPTED, server.result
    driver.advance(SAFE_WITHIN_S)
    motion = robot_motion(driver.robot)
    assert motion.base < STILL_BASE_SPEED, f"base still moving: {motion}"
    assert motion.arm < STILL_JOINT_SPEED, f"arm still moving: {motion}"
    before = robot_pose(driver.robot)
    driver.advance(HOLD_CHECK_S)
    drift = np.abs(robot_pose(driver.robot) - before)
    assert np.all(drift[:2] < HOLD_DRIFT_M), f"base drifted {drift[:3]}"
    assert np.all(drift[3:] < HOLD_DRIFT_RAD), f"arm drifted {drift[3:]}"
    assert server.state is not GoalState.ACTIVE, "a goal started after preemption"


def preempt_while_moving(
    driver: SkillDriver, node: Behaviour, *, max_ticks: int = 100
) -> None:
    """Tick until the robot moves, then ``stop(INVALID)`` while it does."""
    for _ in range(max_ticks):
        status = driver.tick(node)
        assert status == Status.RUNNING, f"{node!r} ended before it moved: {status}"
        if robot_motion(driver.robot).fastest > MOVING_SPEED:
            break
    else:
        raise AssertionError(f"{node!r} never moved the robot in {max_ticks} ticks")
    node.stop(Status.INVALID)
    assert node.status == Status.INVALID


# ------------------------------------------------------------ tree files


def one_skill_tree(folder: Path, skill: str, params_yaml: str) -> Path:
    """Write a tree file with one skill leaf; its ``params:`` lines start at 8.

    Args:
        folder: where to write ``tree.yaml``.
        skill: the registered skill name.
        params_yaml: the params, one ``key: value`` per line (no indent).
    """
    params = textwrap.indent(textwrap.dedent(params_yaml).strip(), " " * 8)
    text = (
        "name: one_skill\n"  # 1
        "root:\n"  # 2
        "  sequence: only\n"  # 3
        "  memory: true\n"  # 4
        "  children:\n"  # 5
        f"    - skill: {skill}\n"  # 6
        "      params:\n"  # 7
        f"{params}\n"  # 8 ...
    )
    path = folder / "tree.yaml"
    path.write_text(text)
    return path


#: The first line of the params in :func:`one_skill_tree`.
PARAMS_LINE = 8


def load_one_skill(path: Path) -> Skill[object]:
    """Load and build a :func:`one_skill_tree` with the default registry.

    Returns:
        The skill leaf (its inputs count as provided by the run).
    """
    registry = default_registry()
    keys = {k for name in registry for k in registry.get(name).INPUTS.values()}
    root = build_tree(load_tree(path, registry=registry, provided_keys=keys), registry)
    (leaf,) = root.children
    assert isinstance(leaf, Skill)
    return leaf


def assert_param_error(
    folder: Path, skill: str, params_yaml: str, *, line: int, mentions: str
) -> SkillParamsError:
    """Loading the params fails before any tick: a ConfigError with file and line."""
    path = one_skill_tree(folder, skill, params_yaml)
    with pytest.raises(SkillParamsError) as caught:
        load_one_skill(path)
    error = caught.value
    assert isinstance(error, ConfigError)
    assert error.source == str(path)
    assert error.line == line
    assert mentions in str(error)
    assert str(error).startswith(f"{path}:{line}: ")
    return error


# -------------------------------------------------------------- pick-up


def pick_up(driver: SkillDriver) -> None:
    """Detect, align, pregrasp and grasp with default params; each must succeed."""
    from skills.align import Align
    from skills.detect import Detect
    from skills.grasp import Grasp
    from skills.pregrasp import Pregrasp

    for skill in (Detect(), Align(), Pregrasp(), Grasp()):
        status = driver.run_skill(skill)
        assert status == Status.SUCCESS, f"{skill!r}: {skill.feedback_message}"
