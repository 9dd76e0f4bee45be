"""Perception's parts on synthetic data: no rendering, exact expectations."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from common import ConfigError, InputError, parse_spec
from world import HSRKinematics, UnknownNameError
from world.perception import (
    HISTOGRAM_BINS,
    AppearanceFeatures,
    AppearanceModel,
    ClusterSettings,
    NotDetected,
    NotDetectedReason,
    Perception,
    PerceptionParams,
    Plane,
    PlaneSearch,
    PointCloud,
    find_support_plane,
    fit_oriented_box,
    head_angles_to_look_at,
    learn_appearance,
    point_cloud,
)
from world.perception.clusters import cluster_objects
from world.robot.readings import RGBDFrame

#: Back-projection is exact up to float32 depth: 1e-6 m at 1 m.
PROJECTION_TOL_M = 1e-6
#: RANSAC + least squares on 2 mm noise: the plane height to well below 1 mm.
PLANE_TOL_M = 5e-4
#: A box sampled densely on its faces: extents and centre to 2 mm (sampling).
BOX_TOL_M = 2e-3
#: Look-at solves to 1e-9 rad; 1e-6 allows for the finite-difference Jacobian.
GAZE_TOL_RAD = 1e-6


def _frame(depth: np.ndarray, T: np.ndarray | None = None) -> RGBDFrame:
    h, w = depth.shape
    K = np.array([[500.0, 0.0, (w - 1) / 2], [0.0, 500.0, (h - 1) / 2], [0, 0, 1]])
    return RGBDFrame(
        time_s=0.0,
        rgb=np.zeros((h, w, 3), np.uint8),
        depth_m=depth.astype(np.float32),
        K=K,
        T_world_camera=np.eye(4) if T is None else T,
    )


def test_point_cloud_back_projects_pixels() -> None:
    depth = np.full((9, 11), 2.0)
    depth[0, 0] = 0.0  # no return
    T = np.eye(4)
    T[:3, 3] = [1.0, 2.0, 3.0]
    cloud = point_cloud(_frame(depth, T), stride=1)
    assert cloud.shape == (9, 11) and cloud.n_valid == 98
    assert not cloud.valid[0, 0] and np.all(np.isnan(cloud.points_world[0, 0]))
    # Pixel (u=10, v=8): x = (10 - 5) * 2 / 500, y = (8 - 4) * 2 / 500, z = 2.
    expected = np.array([1.0 + 0.02, 2.0 + 0.016, 5.0])
    assert np.allclose(cloud.points_world[8, 10], expected, atol=PROJECTION_TOL_M)
    coarse = point_cloud(_frame(depth, T), stride=2)
    assert coarse.shape == (5, 6)
    assert tuple(coarse.pixels_uv[4, 5]) == (10, 8)
    assert not coarse.points_world.flags.writeable


def _floor_and_table(rng: np.random.Generator) -> np.ndarray:
    floor = np.column_stack([rng.uniform(-2, 2, (6000, 2)), np.zeros(6000)])
    table = np.column_stack([rng.uniform(0.4, 1.2, (3000, 2)), np.full(3000, 0.74)])
    box = np.column_stack([rng.uniform(0.6, 0.7, (300, 2)), np.full(300, 0.81)])
    wall = np.column_stack(
        [np.full(1500, 2.5), rng.uniform(-2, 2, 1500), rng.uniform(0, 2, 1500)]
    )
    points = np.vstack([floor, table, box, wall])
    return points + rng.normal(0.0, 0.002, points.shape)


def test_support_plane_is_the_highest_large_horizontal_plane() -> None:
    points = _floor_and_table(np.random.default_rng(1))
    found = find_support_plane(points, np.random.default_rng(0))
    assert found is not None
    plane, inliers = found
    assert plane.normal_world[2] > math.cos(math.radians(1.0))
    assert plane.height_at(np.array([0.8, 0.8])) == pytest.approx(0.74, abs=PLANE_TOL_M)
    assert 2800 < int(inliers.sum()) <= 3100  # the table, not the box top or floor
    again = find_support_plane(points, np.random.default_rng(0))
    assert again is not None and np.array_equal(again[1], inliers)


def test_walls_alone_are_no_support() -> None:
    rng = np.random.default_rng(2)
    wall = np.column_stack([np.zeros(2000), rng.uniform(-1, 1, (2000, 2))])
    assert find_support_plane(wall, np.random.default_rng(0)) is None
    tilted = PlaneSearch(max_tilt_deg=5.0)
    ramp = rng.uniform(-1, 1, (2000, 2))
    ramp = np.column_stack([ramp, 0.2 * ramp[:, 0]])  # 11 deg slope
    assert find_support_plane(ramp, np.random.default_rng(0), tilted) is None


def test_oriented_box_of_a_yawed_box() -> None:
    rng = np.random.default_rng(3)
    size = np.array([0.13, 0.10, 0.07])
    yaw = 0.4
    # Points on the top and two side faces of the box, in its own frame.
    u = rng.uniform(-0.5, 0.5, (4000, 3)) * size
    top = u.copy()
    top[:, 2] = 0.5 * size[2]
    front = u.copy()
    front[:, 0] = -0.5 * size[0]
    side = u.copy()
    side[:, 1] = 0.5 * size[1]
    local = np.vstack([top, front, side]) + np.array([0.0, 0.0, 0.5 * size[2]])
    c, s = math.cos(yaw), math.sin(yaw)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    centre = np.array([0.6, -0.1, 0.74])
    points = local @ R.T + centre
    plane = Plane(
        normal_world=np.array([0.0, 0.0, 1.0]), offset_m=0.74, n_inliers=1, rms_m=0
    )
    box = fit_oriented_box(points, plane)
    assert np.allclose(box.size_m, size, atol=BOX_TOL_M)
    assert np.allclose(
        box.center_world, centre + np.array([0, 0, 0.5 * size[2]]), atol=BOX_TOL_M
    )
    assert box.yaw_rad == pytest.approx(yaw, abs=0.02)
    assert -math.pi / 2 < box.yaw_rad <= math.pi / 2


def _features(hue_bin: int, extents: tuple[float, float, float]) -> AppearanceFeatures:
    hist = np.zeros(math.prod(HISTOGRAM_BINS), np.float32)
    hist[hue_bin * HISTOGRAM_BINS[1] * HISTOGRAM_BINS[2] + 5] = 1.0
    return AppearanceFeatures(histogram=hist, extents_m=np.array(extents))


def test_appearance_model_identifies_saves_and_loads(tmp_path: Path) -> None:
    views = [
        ("red_box", _features(0, (0.13, 0.10, 0.07))),
        ("red_box", _features(0, (0.131, 0.099, 0.07))),
        ("red_can", _features(0, (0.075, 0.075, 0.25))),
        ("blue_box", _features(8, (0.13, 0.10, 0.07))),
    ]
    model = learn_appearance(views, note="synthetic")
    assert model.object_ids == ("blue_box", "red_box", "red_can")
    # Same colour, different size; same size, different colour.
    assert model.identify(_features(0, (0.13, 0.10, 0.07)))[0] == "red_box"
    assert model.identify(_features(0, (0.07, 0.07, 0.24)))[0] == "red_can"
    assert model.identify(_features(8, (0.13, 0.10, 0.07)))[0] == "blue_box"
    path = model.save(tmp_path / "appearance.yaml")
    loaded = AppearanceModel.load(path)
    assert loaded.object_ids == model.object_ids and loaded.note == "synthetic"
    f = _features(0, (0.12, 0.10, 0.07))
    assert loaded.costs(f) == pytest.approx(model.costs(f), rel=1e-4)
    with pytest.raises(UnknownNameError) as info:
        model.require("mug")
    assert isinstance(info.value, InputError) and "red_box" in str(info.value)


def _mixed(
    hues: dict[int, float], extents: tuple[float, float, float]
) -> AppearanceFeatures:
    hist = np.zeros(math.prod(HISTOGRAM_BINS), np.float32)
    for hue_bin, share in hues.items():
        hist[hue_bin * HISTOGRAM_BINS[1] * HISTOGRAM_BINS[2] + 5] = share
    return AppearanceFeatures(histogram=hist, extents_m=np.array(extents))


def test_an_object_seen_in_part_is_judged_by_lower_bounds() -> None:
    # The kitchen's case: a tall can with its top out of view (0.213 of its
    # 0.25 m) looks as high as a box of another colour.
    model = learn_appearance(
        [
            ("box", _mixed({1: 1.0}, (0.07, 0.035, 0.215))),
            ("can", _mixed({0: 1.0}, (0.075, 0.075, 0.25))),
            ("cup", _mixed({0: 1.0}, (0.08, 0.07, 0.07))),
        ],
        note="synthetic",
    )
    cut = _mixed({0: 0.8, 1: 0.2}, (0.07, 0.032, 0.213))
    assert model.identify(cut)[0] == "box"  # taken whole, its height decides
    # In part it can be no smaller than it looks: the colour decides.
    partial = dataclasses.replace(cut, partial=True)
    name, cost = model.identify(partial)
    assert name == "can" and cost < model.costs(cut)["can"]
    # Larger than an object still counts against it: far higher than the cup.
    assert model.costs(partial)["cup"] > 10.0


def test_bad_appearance_file_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("schema_version: 1\nobjects: []\ncolour: red\n")
    with pytest.raises(ConfigError) as info:
        AppearanceModel.load(path)
    assert f"{path}:3" in str(info.value)


def test_target_needs_a_model_that_knows_it() -> None:
    frame = _frame(np.full((20, 20), 1.0))
    with pytest.raises(UnknownNameError):
        Perception().detect(frame, target="mug", rng=np.random.default_rng(0))


def test_a_frame_without_depth_is_not_detected() -> None:
    result = Perception().detect(
        _frame(np.zeros((48, 64))), rng=np.random.default_rng(0)
    )
    assert isinstance(result, NotDetected)
    assert result.failure_reason == "not_detected"
    assert result.reason is NotDetectedReason.NO_DEPTH


def test_params_parse_from_a_skill_mapping() -> None:
    params = parse_spec(
        PerceptionParams,
        {"correction": "extent", "pixel_stride": 3, "plane": {"iterations": 50}},
        source=None,
    )
    assert params.correction == "extent" and params.plane.iterations == 50
    with pytest.raises(ConfigError, match="unknown key"):
        parse_spec(PerceptionParams, {"corection": "extent"}, source=None)
    with pytest.raises(ConfigError):
        parse_spec(PerceptionParams, {"correction": "magic"}, source=None)
    with pytest.raises(ValueError):
        PerceptionParams(pixel_stride=0)


def test_look_at_puts_the_target_on_the_optical_axis(kin: HSRKinematics) -> None:
    joints = {"odom_x": 0.2, "odom_y": -0.1, "odom_t": 0.3, "arm_lift_joint": 0.1}
    target = np.array([1.0, 0.3, 0.6])
    angles = head_angles_to_look_at(kin, joints, target)
    q = kin.configuration(
        {**joints, "head_pan_joint": angles.pan_rad, "head_tilt_joint": angles.tilt_rad}
    )
    T = kin.frame_pose("head_rgbd_sensor", q)
    p = T[:3, :3].T @ (target - T[:3, 3])
    assert p[2] > 0 and math.hypot(p[0], p[1]) / p[2] < GAZE_TOL_RAD
    assert angles.off_axis_rad < GAZE_TOL_RAD and angles.tilt_rad < 0  # looks down
    # Out of reach of the tilt limits: clipped, and the residual says so.
    clipped = head_angles_to_look_at(
        kin, joints, [1.0, 0.3, 0.0], tilt_limits_rad=(-0.2, 0.2)
    )
    assert clipped.tilt_rad == pytest.approx(-0.2) and clipped.off_axis_rad > 0.3


def _cloud(depth: np.ndarray) -> PointCloud:
    return point_cloud(_frame(depth), stride=1)


def test_clusters_split_at_depth_jumps_and_merge_close_parts() -> None:
    depth = np.full((40, 60), 3.0)
    depth[10:30, 10:30] = 1.00  # a near object
    depth[12:28, 30:45] = 1.20  # another, right behind it and touching in the image
    depth[5:8, 50:53] = 1.50  # a speck-sized third: too few points
    mask = depth < 2.0
    settings = ClusterSettings(min_points=20, merge_distance_m=0.01)
    groups = cluster_objects(_cloud(depth), mask, settings)
    assert [g.size for g in groups] == [400, 240]
    # A part that is cut off in depth but within merge_distance of the body joins it.
    depth[30:33, 10:30] = 1.035  # 3.5 cm behind: cut by the 3 cm jump ...
    mask = depth < 2.0
    joined = cluster_objects(
        _cloud(depth), mask, ClusterSettings(min_points=20, merge_distance_m=0.04)
    )
    assert [g.size for g in joined] == [460, 240]  # ... merged back (gap 3.5 cm)


def test_a_sliver_touching_a_large_object_in_the_image_is_part_of_it() -> None:
    depth = np.full((40, 60), 3.0)
    depth[5:35, 10:30] = 1.00  # a box's front face, 600 points
    depth[5:35, 30] = np.linspace(1.05, 1.20, 30)  # its side seen edge-on: one column
    mask = depth < 2.0
    settings = ClusterSettings(min_points=10, merge_distance_m=0.01)
    assert [g.size for g in cluster_objects(_cloud(depth), mask, settings)] == [630]
    apart = ClusterSettings(min_points=10, merge_distance_m=0.01, fragment_fraction=0.0)
    assert [g.size for g in cluster_objects(_cloud(depth), mask, apart)] == [600, 30]


def test_the_image_borders_an_object_touches() -> None:
    from world.perception.perception import image_borders_touched

    shape = (480, 640)
    inside = np.array([[100, 100], [300, 200]], dtype=np.int32)
    assert image_borders_touched(inside, shape, 2) == ()
    # The grid's last row is 478 at a stride of 2, its last column 638.
    corner = np.array([[638, 478], [300, 200]], dtype=np.int32)
    assert image_borders_touched(corner, shape, 2) == ("bottom", "right")
    assert image_borders_touched(corner, shape, 1) == ()  # not the last pixel
    top_left = np.array([[0, 0]], dtype=np.int32)
    assert image_borders_touched(top_left, shape, 2) == ("top", "left")
    assert image_borders_touched(np.zeros((0, 2), dtype=np.int32), shape, 2) == ()


def test_a_plane_mixing_two_levels_is_fitted_again_level() -> None:
    # A table top at 0.42 m seen from near, a seat 4 cm lower beyond it: with
    # the band of a tilted plane the two fit one plane, about 2 degrees off.
    rng = np.random.default_rng(4)
    top = np.column_stack(
        [
            rng.uniform(0.9, 1.5, (6000, 1)),
            rng.uniform(-0.5, 0.5, (6000, 1)),
            np.full((6000, 1), 0.42),
        ]
    )
    seat = np.column_stack(
        [
            rng.uniform(2.0, 2.9, (5000, 1)),
            rng.uniform(-1.0, 1.0, (5000, 1)),
            np.full((5000, 1), 0.38),
        ]
    )
    points = np.vstack([top, seat]) + rng.normal(0.0, 0.002, (11000, 3))
    mixed = PlaneSearch(level_within_deg=89.0)  # the refit off
    found = find_support_plane(points, np.random.default_rng(0), mixed)
    assert found is not None
    tilt = math.degrees(math.acos(float(found[0].normal_world[2])))
    assert tilt > 1.0  # the failure the refit answers
    plane, inliers = find_support_plane(points, np.random.default_rng(0)) or (
        None,
        None,
    )
    assert plane is not None and inliers is not None
    assert math.degrees(math.acos(float(plane.normal_world[2]))) < 0.3
    assert plane.height_at(np.array([1.2, 0.0])) == pytest.approx(0.42, abs=PLANE_TOL_M)
    assert inliers[:6000].mean() > 0.95 and inliers[6000:].mean() < 0.01
    with pytest.raises(ValueError, match="level_within_deg"):
        PlaneSearch(level_within_deg=0.0)


def test_the_support_is_the_main_patch_of_inliers() -> None:
    from world.perception.clusters import _main_support

    mask = np.zeros((40, 60), dtype=bool)
    mask[20:38, 5:55] = True  # the table top
    mask[5, :] = True  # a wall crossing the plane's height: a thin line
    mask[25:30, 58:60] = True  # a small patch beside the top, under a tenth
    kept = _main_support(mask)
    assert kept[20:38, 5:55].all()
    assert not kept[5, :].any() and not kept[25:30, 58:60].any()
    split = np.zeros((40, 60), dtype=bool)
    split[20:38, 5:25] = True  # a top cut in two by an object in front
    split[20:38, 35:55] = True
    assert np.array_equal(_main_support(split), split)
