"""``move_to`` in the living room: around the furniture, around what the laser sees."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from executive.trial.rig import Rig, cached_rig
from skills.errors import SkillInputError
from skills.failure import FailureReason
from skills.move_to import MoveTo, MoveToParams
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    PARAMS_LINE,
    SkillDriver,
    assert_left_safe,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
    preempt_while_moving,
)
from world.navigation import HSR_BASE_RADIUS_M

#: The cookies box stands 0.21 m tall: the base laser (0.18 m up) sees it.
OBJECT = "cookies_box"


@pytest.fixture(scope="module")
def room() -> Rig:
    return cached_rig("living_room", OBJECT)


def _drive(driver: SkillDriver, skill: MoveTo, max_s: float = 60.0) -> list[tuple]:
    """Run the skill; the base's (x, y) at every tick."""
    driver.setup(skill)
    path = []
    end_s = driver.sim.time_s + max_s
    while driver.sim.time_s < end_s:
        status = driver.tick(skill)
        pose = driver.robot.hsr.base_pose()
        path.append((pose.x_m, pose.y_m))
        if status != Status.RUNNING:
            return path
    raise AssertionError(f"still running after {max_s} s: {skill.feedback_message}")


def _clearance_to_furniture(rig: Rig, xy: tuple[float, float]) -> float:
    """Ground truth, for judging: the base centre's distance to the furniture."""
    spec = rig.sim.scene.scene
    boxes = [(spec.table.center_xy_m, spec.table.top_size_m, spec.table.yaw_deg)]
    boxes += [(f.center_xy_m, f.size_m[:2], f.yaw_deg) for f in spec.furniture]
    best = math.inf
    for (cx, cy), (sx, sy), yaw_deg in boxes:
        c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
        dx, dy = xy[0] - cx, xy[1] - cy
        u, v = c * dx + s * dy, -s * dx + c * dy
        ex, ey = max(abs(u) - 0.5 * sx, 0.0), max(abs(v) - 0.5 * sy, 0.0)
        best = min(best, math.hypot(ex, ey))
    return best


def _put_on_floor(rig: Rig, x_m: float, y_m: float) -> None:
    """Stand the cookies box on the floor there (a test's obstacle)."""
    sim = rig.sim
    adr = sim.index.qpos_adr(f"{OBJECT}_joint")
    bottom = rig.sim.scene.object_bottom_m
    sim.data.qpos[adr : adr + 3] = (x_m, y_m, -bottom + 0.001)
    sim.data.qpos[adr + 3 : adr + 7] = (1.0, 0.0, 0.0, 0.0)
    sim.data.qvel[sim.index.qvel_adr(f"{OBJECT}_joint") :][:6] = 0.0
    sim.forward()


def test_drives_to_a_surface_around_the_furniture(room: Rig) -> None:
    driver = SkillDriver(room, seed=1)
    skill = MoveTo(params=MoveToParams(place="side_table"))
    tracker = LifecycleTracker(skill)
    path = _drive(driver, skill)
    assert skill.status == Status.SUCCESS, skill.feedback_message
    goal = room.robot.room_map.places["side_table"]  # type: ignore[union-attr]
    pose = room.robot.hsr.base_pose()
    assert math.hypot(pose.x_m - goal.x_m, pose.y_m - goal.y_m) < 0.025
    assert abs(math.degrees(pose.yaw_rad) - goal.yaw_deg) < 2.0
    # The base disc never came near the furniture, and never touched anything.
    assert min(_clearance_to_furniture(room, xy) for xy in path) > HSR_BASE_RADIUS_M
    assert room.referee.base_contacts == 0
    travelled = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    start = room.sim.scene.scene.robot_start
    assert travelled < 1.3 * math.hypot(goal.x_m - start.x_m, goal.y_m - start.y_m)
    tracker.assert_valid()


def test_goes_around_an_obstacle_the_map_does_not_have(room: Rig) -> None:
    driver = SkillDriver(room, seed=2)
    start = room.sim.scene.scene.robot_start
    goal = room.robot.room_map.places["coffee_table"]  # type: ignore[union-attr]
    # On the straight line from the start to the coffee table.
    box = (0.5 * (start.x_m + goal.x_m), 0.5 * (start.y_m + goal.y_m))
    _put_on_floor(room, *box)
    path = _drive(driver, MoveTo(params=MoveToParams(place="coffee_table")))
    assert driver.robot.hsr.base_pose().x_m == pytest.approx(goal.x_m, abs=0.025)
    nearest = min(math.dist(xy, box) for xy in path)
    assert nearest > HSR_BASE_RADIUS_M + 0.05, nearest
    assert room.referee.base_contacts == 0


def test_replans_when_the_way_is_blocked_while_driving(room: Rig) -> None:
    driver = SkillDriver(room, seed=3)
    skill = MoveTo(params=MoveToParams(place="coffee_table"))
    driver.setup(skill)
    for _ in range(20):  # 2 s: on its way
        assert driver.tick(skill) == Status.RUNNING
    pose = room.robot.hsr.base_pose()
    ahead = (
        pose.x_m + 0.7 * math.cos(pose.yaw_rad),
        pose.y_m + 0.7 * math.sin(pose.yaw_rad),
    )
    _put_on_floor(room, *ahead)
    path = []
    while skill.status == Status.RUNNING or not path:
        driver.tick(skill)
        p = room.robot.hsr.base_pose()
        path.append((p.x_m, p.y_m))
        assert driver.sim.time_s < 90.0
    assert skill.status == Status.SUCCESS, skill.feedback_message
    assert "1 replans" in skill.feedback_message or skill.feedback_message.startswith(
        "at "
    )
    assert min(math.dist(xy, ahead) for xy in path) > HSR_BASE_RADIUS_M
    assert room.referee.base_contacts == 0


def test_a_goal_in_the_furniture_is_path_blocked(room: Rig) -> None:
    driver = SkillDriver(room, seed=0)
    sofa = next(f for f in room.sim.scene.scene.furniture if f.name == "sofa")
    skill = MoveTo(params=MoveToParams(pose=(*sofa.center_xy_m, 0.0)))
    driver.setup(skill)
    assert driver.tick(skill) == Status.FAILURE
    failure = skill.failure
    assert failure is not None and failure.reason is FailureReason.PATH_BLOCKED
    assert "goal" in failure.message and "nearest obstacle" in failure.message
    assert room.robot.server.result is None or not room.robot.server.state.name == (
        "ACTIVE"
    )


def test_an_unknown_place_names_the_places(room: Rig) -> None:
    driver = SkillDriver(room, seed=0)
    with pytest.raises(SkillInputError) as caught:
        driver.setup(MoveTo(params=MoveToParams(place="kitchen")))
    assert "unknown place 'kitchen'" in str(caught.value)
    assert set(caught.value.choices) >= {"start", "coffee_table", "side_table"}


def test_preempted_while_driving_leaves_the_robot_safe(room: Rig) -> None:
    driver = SkillDriver(room, seed=0)
    skill = MoveTo(params=MoveToParams(place="side_table"))
    driver.setup(skill)
    preempt_while_moving(driver, skill)
    assert_left_safe(driver, had_server_goal=True)


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "move_to", "place: side_table\nlaser: false")
    skill = load_one_skill(path)
    assert isinstance(skill, MoveTo)
    assert skill.params == MoveToParams(place="side_table", laser=False)
    assert_param_error(
        tmp_path, "move_to", "robot_radius_m: 0.1", line=PARAMS_LINE, mentions="0.2"
    )
    assert_param_error(
        tmp_path, "move_to", "goal: sofa", line=PARAMS_LINE, mentions="goal"
    )
    with pytest.raises(ValueError, match="robot_radius_m"):
        MoveToParams(robot_radius_m=0.15)
    assert np.isfinite(MoveToParams().robot_radius_m)
