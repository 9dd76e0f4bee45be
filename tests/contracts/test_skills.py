"""Every registered skill keeps the Skill contract, on paper and on the robot.

Looped over :func:`executive.trees.registry.default_registry` (STYLE principle 19), so a
new skill is checked the moment it is registered: its params reject unknown keys
with the file and line, its ports name keys some registered skill writes, and on
the simulated HSR every tick returns a valid status (a FAILURE with a typed
reason) and ``stop(INVALID)`` leaves the robot safe.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from common import ConfigError, parse_spec
from executive.trees.registry import default_registry
from executive.trial.rig import Rig
from skills.failure import Failure, FailureReason
from skills.keys import (
    FAILURE,
    GRASP_PLAN,
    GRASP_WIDTH,
    PLACE_TARGET,
    TARGET_POSE,
    is_valid_key,
)
from skills.skill import Skill
from skills.target import Target
from tests.skills.robot_rig import (
    GRASPABLE,
    MOVING_SPEED,
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    robot_motion,
)
from world.wholebody.goals import GoalState

REGISTRY = default_registry()
NAMES = REGISTRY.names()
#: How long a skill may run before it is preempted if it has not moved the robot
#: by then [s of sim time]; long enough for grasp to open and start approaching.
MAX_BEFORE_PREEMPT_S = 3.0
VALID = (Status.RUNNING, Status.SUCCESS, Status.FAILURE)


def _detected(driver: SkillDriver) -> Target:
    detect = REGISTRY.get("detect")()
    assert driver.run_skill(detect) == Status.SUCCESS, detect.feedback_message
    return driver.target()


def _beside(driver: SkillDriver) -> Target:
    target = driver.target()
    position = np.array(target.position_world) + np.array([0.0, -0.15, 0.0])
    return dataclasses.replace(
        target, position_world=position, detection=None, frame=None
    )


#: What the run has on the blackboard for each key some skill reads, as the
#: nodes before it would have left it: the detected box, a place beside it, and
#: the grip width of the noodle box. A new input key needs an entry here.
def _planned(driver: SkillDriver) -> object:
    """What plan_grasp leaves for the detected target (its best plan, run or not)."""
    from skills.plan_grasp import PlanGrasp, PlanGraspParams

    planner = PlanGrasp(name="plan_grasp", params=PlanGraspParams(enforce=False))
    driver.setup(planner)
    plan, _ranking = planner.plan_now()
    return plan


INPUT_VALUES: dict[str, Callable[[SkillDriver], object]] = {
    TARGET_POSE: _detected,
    PLACE_TARGET: _beside,
    GRASP_WIDTH: lambda driver: 0.095,
    GRASP_PLAN: _planned,
    # the latest failure of the run, as a failing skill writes it
    FAILURE: lambda driver: Failure(
        reason=FailureReason.MISSED_GRASP,
        node="pick_up/grasp",
        sim_time_s=0.0,
        message="verify grip: gripper closed to -0.2 mm",
        facts={
            "phase": "verify grip",
            "hand_x_m": 0.6,
            "hand_y_m": 0.0,
            "hand_z_m": 0.8,
        },
    ),
}


def _outputs() -> set[str]:
    # every skill writes the failure key when it fails (Skill.fail)
    declared = {key for name in NAMES for key in REGISTRY.get(name).OUTPUTS.values()}
    return declared | {FAILURE}


@pytest.mark.parametrize("name", NAMES)
def test_params_are_frozen_strict_and_validate(name: str) -> None:
    cls = REGISTRY.get(name)
    params = cls.Params
    assert dataclasses.is_dataclass(params)
    assert params.__dataclass_params__.frozen  # type: ignore[attr-defined]
    assert params.__pydantic_config__["extra"] == "forbid"
    default = params()  # every shipped skill runs with its defaults
    assert parse_spec(params, {}, source="t.yaml") == default
    with pytest.raises(ConfigError, match="not_a_param") as caught:
        parse_spec(params, {"not_a_param": 1}, source="t.yaml")
    fields = tuple(f.name for f in dataclasses.fields(params))
    assert set(caught.value.choices) == set(fields)
    if fields:
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(default, fields[0], getattr(default, fields[0]))


@pytest.mark.parametrize("name", NAMES)
def test_node_builds_with_defaults_and_declares_valid_ports(name: str) -> None:
    cls = REGISTRY.get(name)
    node = cls(name=name)
    assert isinstance(node, Skill)
    assert repr(node).startswith(f"{cls.__name__}(name={name!r}")
    assert node.status == Status.INVALID
    for key in (*cls.INPUTS.values(), *cls.OUTPUTS.values()):
        assert is_valid_key(key), key
    unwritten = set(cls.INPUTS.values()) - _outputs()
    assert not unwritten, f"{name} reads {unwritten}, which no registered skill writes"


def test_every_input_key_has_a_contract_value() -> None:
    inputs = {key for name in NAMES for key in REGISTRY.get(name).INPUTS.values()}
    missing = inputs - set(INPUT_VALUES)
    assert not missing, f"add how the run provides {missing} to INPUT_VALUES"


# ---------------------------------------------------------- on the robot


@pytest.mark.parametrize("name", NAMES)
def test_on_the_robot_valid_statuses_and_safe_on_invalid(rig: Rig, name: str) -> None:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    cls = REGISTRY.get(name)
    needed = [TARGET_POSE, *cls.INPUTS.values()]  # later values build on the target
    for key in dict.fromkeys(needed):
        py_trees.blackboard.Blackboard.set("/" + key, INPUT_VALUES[key](driver))
    node = cls(name=name)
    driver.setup(node)
    end_s = driver.sim.time_s + MAX_BEFORE_PREEMPT_S
    had_goal = False
    while True:
        now_s = driver.sim.time_s
        status = driver.tick(node)
        assert status in VALID, f"{name} returned {status}"
        assert isinstance(node.feedback_message, str)
        had_goal = rig.robot.server.state is GoalState.ACTIVE
        if status == Status.FAILURE:
            failure = assert_fresh_failure(node, now_s)
            assert isinstance(failure.reason, FailureReason)
        if status != Status.RUNNING:
            break
        if robot_motion(rig.robot).fastest > MOVING_SPEED or driver.sim.time_s > end_s:
            break
    node.stop(Status.INVALID)
    assert node.status == Status.INVALID
    assert_left_safe(driver, had_server_goal=had_goal)
