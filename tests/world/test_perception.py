"""Perception on real rendered head-camera frames of the two tables.

The referee gives the truth to compare with; perception itself only gets the
frames, with the robot file's depth model (noise, disparity steps, holes).
Tolerances come from bench_perception (20 placements per object, its "noisy"
columns).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest
from numpy.typing import NDArray

from world import HSR, HSRKinematics, Sim, load_scene_spec
from world.perception import (
    Arrangement,
    Detection,
    NotDetected,
    NotDetectedReason,
    Perception,
    PerceptionParams,
    arrange_objects,
    build_arrangement,
    learn_appearance_from_views,
    look_at,
    render_training_views,
    table_view_target,
)
from world.referee import Referee
from world.robot.readings import RGBDFrame
from world.scene.objects import ObjectSpec
from world.scene.placement import ObjectPlacement

#: Eq. (8) averages the visible surface only: the benchmark's largest mean error
#: over these objects is 47 mm (noodle box, dining table; p95 52 mm); 60 mm still
#: catches a wrong object or a wrong frame.
EQ8_TOL_M = 0.060
#: With the extent correction a box whose top is in view is located to within
#: 1 mm on rendered depth, 4-5 mm through the depth model (p95 8 mm, noodle box
#: on the dining table: the noise widens the footprint and lifts the top, the
#: holes at the top's far edge shorten it); 10 mm bound.
EXTENT_BOX_TOL_M = 0.010
#: Rounded objects keep a bias along the line of sight (hidden far side): 19 mm
#: mean, 21 mm p95 with the depth model (light ball, dining table; 15 mm on
#: rendered depth); 25 mm bound.
EXTENT_ROUND_TOL_M = 0.025
#: The table top is found within 1 mm (the plane averages thousands of noisy
#: points); 3 mm bound.
TABLE_TOL_M = 0.003
#: The box reaches the object's highest point, which the depth noise lifts by
#: 1-2 standard deviations of the top's points (3-4 mm at 1 m); 6 mm bound.
BOX_HEIGHT_TOL_M = 0.006
#: Identified objects are located like single ones (extent correction), the
#: rounded ones' bias included.
IDENTIFIED_TOL_M = EXTENT_ROUND_TOL_M

SETTLE_S = 1.0


def _height(obj: ObjectSpec) -> float:
    s = obj.shape
    if s.box is not None:
        return s.box.size_m[2]
    if s.sphere is not None:
        return s.sphere.diameter_m
    if s.cup is not None:
        return s.cup.height_m
    if s.tube is not None:
        return s.tube.height_m
    raise AssertionError(f"no height rule for {obj.name}")


def _look_and_capture(sim: Sim, hsr: HSR, kin: HSRKinematics) -> RGBDFrame:
    look_at(hsr, kin, table_view_target(sim.scene.scene))
    sim.advance(SETTLE_S)
    return hsr.rgbd()


def _truth(referee: Referee, obj: ObjectSpec) -> NDArray[np.float64]:
    """Centre of an axially symmetric object: half its height up its axis."""
    centre = np.array([0.0, 0.0, 0.5 * _height(obj), 1.0])
    return np.asarray(referee.object_pose() @ centre)[:3]


CASES = [
    ("dining_table", "noodle_box", True),
    ("dining_table", "light_ball", False),
    ("dining_table", "cup", False),
    ("coffee_table", "salt_box", True),
    ("coffee_table", "stress_ball", False),
    ("coffee_table", "duct_tape", False),
]


@pytest.mark.parametrize(("scene", "obj", "boxy"), CASES)
def test_detects_objects_on_both_tables(
    scene: str, obj: str, boxy: bool, kin: HSRKinematics
) -> None:
    eq8 = Perception(PerceptionParams(correction="none"))
    extent = Perception(PerceptionParams(correction="extent"))
    with Sim.load(scene, obj) as sim:
        hsr, referee = HSR(sim), Referee(sim)
        sim.reset(7)
        frame = _look_and_capture(sim, hsr, kin)
        truth = _truth(referee, sim.scene.obj)
        a = eq8.detect(frame, rng=np.random.default_rng(0))
        b = extent.detect(frame, rng=np.random.default_rng(0))
        assert isinstance(a, Detection) and isinstance(b, Detection)
        camera = frame.T_world_camera[:3, 3]
    # eq. (8) is the mean of the points; the extent option moves it, nothing else.
    assert np.allclose(a.centroid_world, a.points_world.mean(axis=0), atol=1e-3)
    assert np.array_equal(a.centroid_world, b.centroid_world)
    assert np.array_equal(a.position_world, a.centroid_world)
    assert np.array_equal(b.position_world, b.box.center_world)
    assert a.n_candidates == 1 and a.label is None and a.score == 1.0
    assert abs(a.table_height_m - sim.scene.table_top_z_m) < TABLE_TOL_M
    err_eq8 = float(np.linalg.norm(a.position_world - truth))
    err_ext = float(np.linalg.norm(b.position_world - truth))
    assert err_eq8 < EQ8_TOL_M
    assert err_ext < (EXTENT_BOX_TOL_M if boxy else EXTENT_ROUND_TOL_M)
    assert err_ext < err_eq8
    # The visible-surface bias: eq. (8) lies nearer the camera, horizontally, and
    # higher than the centre (the top and the front are what the camera sees).
    near = np.linalg.norm(a.centroid_world[:2] - camera[:2])
    assert near < np.linalg.norm(truth[:2] - camera[:2])
    assert a.centroid_world[2] > truth[2]
    assert b.box.size_m[2] == pytest.approx(
        _height(sim.scene.obj), abs=BOX_HEIGHT_TOL_M
    )


def test_same_frame_and_seed_give_the_same_detection(kin: HSRKinematics) -> None:
    perception = Perception(PerceptionParams(correction="extent"))
    with Sim.load("coffee_table", "mug") as sim:
        hsr = HSR(sim)
        sim.reset(3)
        frame = _look_and_capture(sim, hsr, kin)
    first = perception.detect(frame, rng=np.random.default_rng(11))
    again = perception.detect(frame, rng=np.random.default_rng(11))
    other = perception.detect(frame, rng=np.random.default_rng(12))
    assert isinstance(first, Detection) and isinstance(again, Detection)
    assert isinstance(other, Detection)
    for name in ("position_world", "centroid_world", "points_world"):
        assert np.array_equal(getattr(first, name), getattr(again, name))
    assert first.table_height_m == again.table_height_m
    # Another RANSAC seed finds the same plane to well within a millimetre.
    assert abs(other.table_height_m - first.table_height_m) < 1e-3
    assert np.linalg.norm(other.position_world - first.position_world) < 2e-3


# ----------------------------------------------------------- several objects
OBJECTS = ("mug", "cup", "salt_box", "stress_ball", "sponge")
#: Where each stands in the dining table frame (apart, all in view).
LAYOUT = {
    "mug": ObjectPlacement(x_from_near_edge_m=0.12, y_m=-0.22, yaw_rad=0.5),
    "cup": ObjectPlacement(x_from_near_edge_m=0.25, y_m=-0.05, yaw_rad=0.0),
    "salt_box": ObjectPlacement(x_from_near_edge_m=0.10, y_m=0.05, yaw_rad=0.3),
    "stress_ball": ObjectPlacement(x_from_near_edge_m=0.28, y_m=0.20, yaw_rad=0.0),
}


@pytest.fixture(scope="module")
def dining_arrangement() -> Iterator[tuple[Arrangement, Sim, HSR]]:
    arrangement = build_arrangement("dining_table", OBJECTS)
    with Sim(arrangement.scene) as sim:
        yield arrangement, sim, HSR(sim)


@pytest.fixture(scope="module")
def identifier() -> Perception:
    """Appearances learned from two rendered views of each object alone."""
    views = render_training_views(["dining_table"], OBJECTS, views_per_object=2, seed=5)
    params = PerceptionParams(correction="extent")
    model = learn_appearance_from_views(
        Perception(params), views, np.random.default_rng(0), note="test"
    )
    assert model.object_ids == tuple(sorted(OBJECTS))
    return Perception(params, model)


def test_identifies_each_object_among_several(
    dining_arrangement: tuple[Arrangement, Sim, HSR],
    identifier: Perception,
    kin: HSRKinematics,
) -> None:
    arrangement, sim, hsr = dining_arrangement
    sim.reset(0)
    arrange_objects(sim, arrangement, LAYOUT)
    frame = _look_and_capture(sim, hsr, kin)
    # Truth: the bodies' poses in the sim (the test may read them).
    for name in LAYOUT:
        result = identifier.detect(frame, target=name, rng=np.random.default_rng(1))
        assert isinstance(result, Detection), result
        assert result.label == name and result.n_candidates == len(LAYOUT)
        body = sim.index.body_id(name)
        obj = next(o for o in arrangement.objects if o.name == name)
        truth = sim.data.xpos[body].copy()
        if name != "mug":  # the mug's box includes its handle
            truth[2] += 0.5 * _height(obj)
            assert np.linalg.norm(result.position_world - truth) < IDENTIFIED_TOL_M
        else:
            assert np.linalg.norm(result.position_world[:2] - truth[:2]) < 0.05
    # The sponge is not on the table: asking for it is a typed not-detected.
    missing = identifier.detect(frame, target="sponge", rng=np.random.default_rng(1))
    assert isinstance(missing, NotDetected)
    assert missing.reason is NotDetectedReason.TARGET_NOT_FOUND
    assert missing.n_candidates == len(LAYOUT) and missing.failure_reason == (
        "not_detected"
    )
    # Without a target the largest object is reported, with its label.
    largest = identifier.detect(frame, rng=np.random.default_rng(1))
    assert isinstance(largest, Detection) and largest.label in LAYOUT
    # The others on the surface come with it (a grasp's neighbours).
    assert len(largest.others) == len(LAYOUT) - 1
    # "Any object, nearest first": the one nearest a point, by the truth.
    for name in LAYOUT:
        body = sim.data.xpos[sim.index.body_id(name)]
        near = identifier.detect(
            frame, rng=np.random.default_rng(1), nearest_to_xy=(body[0], body[1])
        )
        assert isinstance(near, Detection) and near.label == name


def test_empty_table_is_not_detected(
    dining_arrangement: tuple[Arrangement, Sim, HSR], kin: HSRKinematics
) -> None:
    arrangement, sim, hsr = dining_arrangement
    sim.reset(0)
    arrange_objects(sim, arrangement, {})  # every object parked off the table
    frame = _look_and_capture(sim, hsr, kin)
    result = Perception().detect(frame, rng=np.random.default_rng(0))
    assert isinstance(result, NotDetected)
    assert result.reason is NotDetectedReason.NO_OBJECT
    assert result.table_height_m == pytest.approx(0.74, abs=TABLE_TOL_M)


def test_no_table_in_view_is_not_detected(
    dining_arrangement: tuple[Arrangement, Sim, HSR],
) -> None:
    _, sim, hsr = dining_arrangement
    sim.reset(0)
    hsr.command_head(math.pi / 2, 0.3)  # look sideways and up, at the wall-less room
    sim.advance(2.5)
    result = Perception().detect(hsr.rgbd(), rng=np.random.default_rng(0))
    assert isinstance(result, NotDetected)
    assert result.reason in (NotDetectedReason.NO_SUPPORT, NotDetectedReason.NO_DEPTH)


def test_table_view_target_is_over_the_placement_region() -> None:
    spec = load_scene_spec("dining_table")
    target = table_view_target(spec)
    near_edge = spec.table.center_xy_m[0] - 0.5 * spec.table.top_size_m[0]
    lo, hi = spec.placement.x_from_near_edge_m
    assert near_edge + lo < target[0] < near_edge + hi
    assert target[2] > spec.table.top_height_m
