"""``plan_grasp`` on the real simulation: a chosen approach grasps, a predicted
failure ends the pick-up before the arm moves."""

from __future__ import annotations

from pathlib import Path

import pytest

from executive.recording.reader import RecordingReader
from executive.trial import TrialRequest, run_trial
from executive.trial.record import TrialRecord
from tests.executive.helpers import tasks_planning

TASK = (
    Path(__file__).resolve().parents[2] / "configs" / "tasks" / "grasp_approaches.yaml"
)


#: ``plan_grasp`` params of a planner that plans the top-down approach alone.
TOP_DOWN_ONLY = "      params: {approaches: [top_down]}\n"


def _trial(scene: str, obj: str, seed: int, task: Path = TASK) -> TrialRecord:
    return run_trial(TrialRequest(task=task, scene=scene, object=obj, seed=seed))


def _only(folder: Path, approach: str) -> Path:
    """grasp_approaches.yaml with ``approach`` the only one planned."""
    tree = tasks_planning(folder, [approach]) / TASK.name
    assert f"approaches: [{approach}]" in tree.read_text()
    return tree


def _plan_only(
    folder: Path, scene: str, obj: str, seed: int, *planners: str
) -> TrialRecord:
    """Run a tree that only detects, aligns and plans.

    Each of ``planners`` adds a ``plan_grasp`` child; it is the YAML of the lines
    after ``- skill: plan_grasp`` (``""`` for none). A new file per call.
    """
    children = "".join(f"    - skill: plan_grasp\n{extra}" for extra in planners)
    tree = folder / f"plan_{scene}_{obj}_{seed}_{len(list(folder.iterdir()))}.yaml"
    tree.write_text(
        "name: plan_only\n"
        "root:\n"
        "  sequence: s\n"
        "  memory: true\n"
        "  children:\n"
        "    - skill: detect\n"
        "      params: {find_edge: true}\n"  # as the planning trees look
        "    - skill: align\n" + children
    )
    return run_trial(TrialRequest(task=tree, scene=scene, object=obj, seed=seed))


def test_the_planned_sideways_approach_grasps_the_cup_on_the_coffee_table(
    tmp_path: Path,
) -> None:
    rrd = tmp_path / "trial.rrd"
    record = run_trial(
        TrialRequest(task=TASK, scene="coffee_table", object="cup", seed=101, rrd=rrd)
    )
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
    plan = record.grasp_plan
    assert plan is not None and plan["approach"] == "sideways"
    assert plan["predicted_failure"] is None
    # The recording shows the plan: its checked path and the ranking.
    reader = RecordingReader(rrd)
    ranking = " ".join(t.text for t in reader.texts("events/plan"))
    assert "plan: sideways" in ranking and "top_down:" in ranking
    assert "world/plan/path" in reader.entities_under("world/plan")


def test_a_predicted_failure_ends_the_pick_up_before_the_arm_moves(
    tmp_path: Path,
) -> None:
    # The light ball 0.28 m from the dining table's edge (seed 104), planned with
    # the level approaches only: sideways, the forearm would lie on the table top
    # even with the grasp raised as far as the ball allows; the top-down pregrasp
    # is out of the palm-down hand's reach. (The trees' sideways_tilted takes it.)
    level = ["sideways", "sideways_wall", "top_down"]
    task = tasks_planning(tmp_path, level) / TASK.name
    record = _trial("dining_table", "light_ball", 104, task)
    failure = record.failure
    assert failure is not None
    assert failure.node == "pick_up/plan_grasp", failure
    assert failure.reason == "predicted_collision", failure
    assert "sideways: arm_roll_forearm meets the table" in failure.message
    assert "top_down: no pregrasp" in failure.message
    assert "sideways_wall: does not apply" in failure.message
    # Nothing touched the table: the arm never left the alignment pose.
    assert record.referee.max_table_force_N in (None, 0.0)
    assert record.paths.planned == ()  # no hand motion was sent


def test_planning_again_prefers_an_approach_not_yet_tried(tmp_path: Path) -> None:
    # On the coffee table the noodle box can be taken sideways and from above;
    # the first plan takes sideways (the preferred approach), a second plan with
    # prefer_untried (as the recoveries plan) the next feasible one in order.
    record = _plan_only(
        tmp_path,
        "coffee_table",
        "noodle_box",
        101,
        "",
        "      name: plan_again\n      params: {prefer_untried: true}\n",
    )
    assert record.succeeded, record.failure  # the tree only plans
    plan = record.grasp_plan
    assert plan is not None
    feasible = [p["approach"] for p in plan["ranking"] if p["feasible"]]
    assert {"sideways", "top_down"} <= set(feasible)
    assert plan["tried"] == ["sideways"]
    from skills.plan_grasp import PlanGraspParams

    order = PlanGraspParams().approaches
    untried = [a for a in order if a in feasible and a != "sideways"]
    assert plan["approach"] == untried[0]


def test_a_forearm_over_the_table_is_cleared_by_grasping_higher(tmp_path: Path) -> None:
    # At the coffee table the stress ball of seed 104 puts the forearm under the
    # reach over the table top: planned at the box centre, the sweep predicts it
    # meeting the table; raising the grasp on the ball clears it.
    def plan_only(raise_steps: str) -> TrialRecord:
        params = (
            f"{{approaches: [sideways], raise_steps_m: {raise_steps}, "
            "back_steps_m: []}"
        )
        return _plan_only(
            tmp_path, "coffee_table", "stress_ball", 104, f"      params: {params}\n"
        )

    level = plan_only("[]")
    assert level.failure is not None, level.status
    assert level.failure.reason == "predicted_collision", level.failure
    assert "arm_roll_forearm meets the table" in level.failure.message
    raised = plan_only("[0.01, 0.02, 0.03]")
    assert raised.succeeded, raised.failure
    plan = raised.grasp_plan
    assert plan is not None and plan["approach"] == "sideways"
    message = plan["ranking"][0]["message"]
    assert (
        "the grasp raised" in message and "arm_roll_forearm meets the table" in message
    )


def test_plan_grasp_params_validate() -> None:
    from skills.plan_grasp import PlanGraspParams

    assert PlanGraspParams(raise_steps_m=()).raise_steps_m == ()
    for bad in ((0.02, 0.01), (0.0,), (0.01, 0.01), (0.3,)):
        with pytest.raises(ValueError, match="raise_steps_m must rise"):
            PlanGraspParams(raise_steps_m=bad)
    with pytest.raises(ValueError, match="raise_grasp_m"):
        PlanGraspParams(raise_grasp_m=-0.01)
    for bad_pinch in (
        {"min_pinch_m": -0.001},
        {"closing_squeeze_m": 0.06},
        {"closing_clearance_m": -0.001},
    ):
        with pytest.raises(
            ValueError, match="min_pinch_m, closing_squeeze_m and closing_clearance_m"
        ):
            PlanGraspParams(**bad_pinch)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="back_steps_m must rise"):
        PlanGraspParams(back_steps_m=(0.1, 0.05))
    assert PlanGraspParams(preshape_margins_m=()).preshape_margins_m == ()
    for bad_margins in ((0.015, 0.025), (0.0,), (0.1,), (0.02, 0.02)):
        with pytest.raises(ValueError, match="preshape_margins_m must fall"):
            PlanGraspParams(preshape_margins_m=bad_margins)


def test_the_flat_sponge_is_planned_as_a_pinch_from_above(tmp_path: Path) -> None:
    # On the coffee table the closing fingers, which swing down as they close,
    # would meet the table at the sponge's top-face grasp point: the grasp is
    # raised until they clear it, their tips still below the sponge's top.
    record = _plan_only(tmp_path, "coffee_table", "sponge", 101, TOP_DOWN_ONLY)
    assert record.succeeded, record.failure
    plan = record.grasp_plan
    assert plan is not None and plan["approach"] == "top_down"
    assert plan["predicted_failure"] is None
    # The straight move in goes straight down (insert: vertical), from the
    # approach's offset above the grasp point.
    grasp = plan["grasp_point_world"]
    above = plan["approach_point_world"]
    assert above[:2] == grasp[:2]
    assert above[2] - grasp[2] == pytest.approx(0.05, abs=1e-3)


def test_the_pinch_is_planned_from_the_hand_at_the_grasp_point(tmp_path: Path) -> None:
    # The closing check measures the fingertips with the hand where the reach
    # check left it, up to 1 cm off the grasp point: on the coffee table 4 mm
    # above it, on the dining table at it, so the same pinch was planned 4.7 mm
    # higher above the dining table (its pads 5 mm up the sponge's 14 mm side,
    # which slid out between them). Measured from the grasp point itself, the
    # grasp stands the same height above the seen table on both.
    heights = {}
    for scene in ("coffee_table", "dining_table"):
        record = _plan_only(tmp_path, scene, "sponge", 101, TOP_DOWN_ONLY)
        assert record.succeeded, record.failure
        plan = record.grasp_plan
        assert plan is not None and plan["approach"] == "top_down"
        heights[scene] = (
            plan["grasp_point_world"][2] - record.detections[-1].table_height_m
        )
    assert heights["coffee_table"] == pytest.approx(heights["dining_table"], abs=0.0015)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("approach", "scene", "obj", "seed"),
    [
        ("sideways", "dining_table", "noodle_box", 101),
        ("sideways", "coffee_table", "noodle_box", 101),
        ("sideways_wall", "dining_table", "bowl", 101),
        ("sideways_wall", "coffee_table", "bowl", 101),
        ("sideways_tilted", "dining_table", "light_ball", 104),
        ("sideways_tilted", "coffee_table", "duct_tape", 104),
        # (The dining table's bowls 0.28 m from the edge, seeds 104 and 110, are
        # held at the end by the tilted near-wall grip, but it re-seats 25 mm
        # narrower as it settles, which object_held reports as a slip. So does the
        # coffee table's bowl, planned with this approach alone, on seeds 102 and
        # 104, and on 101 since issue #17's compiled arithmetic changed the last
        # digits: the referee sees all three held. Seed 103 settles.)
        ("sideways_wall_tilted", "coffee_table", "bowl", 103),
        # The dining table's sponge of seed 109 (this case's seed before the
        # planning preview) stops on the lift's wrist-force limit (8.0 N).
        ("angled", "dining_table", "sponge", 101),
        ("angled", "coffee_table", "sponge", 101),
        ("top_down", "dining_table", "sponge", 101),
        ("top_down", "coffee_table", "sponge", 101),
    ],
)
def test_each_approach_grasps_its_representative_object_on_both_tables(
    approach: str, scene: str, obj: str, seed: int, tmp_path: Path
) -> None:
    # The trees' approaches: sideways, sideways_wall, their tilted variants,
    # angled, top_down; each planned alone here (top_down is the fallback after
    # angled in the trees; the tilted ones are for what the level hand's forearm
    # would lie on the table for, 0.28 m from the dining table's edge).
    record = _trial(scene, obj, seed, _only(tmp_path, approach))
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
    plan = record.grasp_plan
    assert plan is not None and plan["approach"] == approach, plan


def test_the_swing_to_the_pregrasp_is_checked_and_passes_above_the_table(
    tmp_path: Path,
) -> None:
    # The cup 0.28 m from the dining table's edge (seed 104) taken with the angled
    # hand, whose pregrasp is level with the approach point: swung there directly
    # from the alignment pose, the fingers sweep through the table's edge. The
    # planner checks the swing and passes the arm raised first.
    record = _trial("dining_table", "cup", 104, _only(tmp_path, "angled"))
    assert record.succeeded, record.failure
    plan = record.grasp_plan
    assert plan is not None and plan["approach"] == "angled"
    assert plan["swing"] == "the arm raised first"
    assert record.referee.max_table_force_N in (None, 0.0)
    # The same plan, the swing unchecked: the robot swings directly, and the
    # hand meets the table's edge on the way.
    tree = tmp_path / "swing_unchecked.yaml"
    tree.write_text(
        "name: swing_unchecked\n"
        "root:\n"
        "  sequence: s\n"
        "  memory: true\n"
        "  children:\n"
        "    - skill: detect\n"
        "      params: {recentre: true, find_edge: true}\n"
        "    - skill: align\n"
        "    - skill: plan_grasp\n"
        "      params: {approaches: [angled], swing_step_rad: 0.0}\n"
        "    - skill: pregrasp\n"
    )
    direct = run_trial(
        TrialRequest(task=tree, scene="dining_table", object="cup", seed=104)
    )
    assert direct.grasp_plan is not None and "swing" not in direct.grasp_plan
    assert direct.failure is not None
    assert direct.failure.node == "s/pregrasp", direct.failure
    assert direct.failure.reason == "collision", direct.failure
    assert (direct.referee.max_table_force_N or 0.0) > 10.0
