"""The base laser range finder: beams, geometry, self-filtering and seeding.

The expected ranges come from the dining table as the scene file describes it
(top 0.80 x 1.20 m centred at x = 0.85 m, 0.05 m square legs inset by one leg
width), intersected beam by beam in 2D: the scan plane (0.1844 m) is below the
table top and above the floor, so the legs are all a level beam can meet.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator

import mujoco
import numpy as np
import pytest
from numpy.typing import NDArray

from world import HSR, LaserScan, LaserSpec, Sim
from world.robot import LASER_SITE, BaseLaser
from world.robot.depth_model import apply_depth_model
from world.robot.hsr import LASER_STREAM_KEY, laser_seed_sequence
from world.robot.names import CAMERA_NAME, ROBOT_ROOT

#: The sensor on base_link (hsrb.xml's base_range_sensor_link).
SENSOR_FORWARD_M = 0.1675
SENSOR_HEIGHT_M = 0.1844
#: The dining table's legs (configs/scenes/dining_table.yaml): centres, half width.
TABLE_X_M = 0.85
LEG_HALF_M = 0.025
LEG_X_OFFSET_M = 0.5 * 0.80 - 0.05
LEG_Y_OFFSET_M = 0.5 * 1.20 - 0.05
NEAR_LEGS = (
    (TABLE_X_M - LEG_X_OFFSET_M, LEG_Y_OFFSET_M),
    (TABLE_X_M - LEG_X_OFFSET_M, -LEG_Y_OFFSET_M),
)
FAR_LEGS = (
    (TABLE_X_M + LEG_X_OFFSET_M, LEG_Y_OFFSET_M),
    (TABLE_X_M + LEG_X_OFFSET_M, -LEG_Y_OFFSET_M),
)
LEGS = (*NEAR_LEGS, *FAR_LEGS)
EXACT_TOL_M = 1e-6  # noise-free ranges against the 2D intersection
NOISE_STD_M = 0.01
NOISY_TOL_M = 0.045  # 4.5 sigma of the range noise
#: Arm poses that bring the arm or hand into the scan plane in front of the base
#: (the second hangs the upper arm down across the table's left legs' bearings).
ARM_IN_THE_PLANE = (
    {"arm_flex_joint": -1.57, "wrist_flex_joint": -1.57, "arm_roll_joint": 0.0},
    {"arm_flex_joint": -2.62, "wrist_flex_joint": 0.0, "arm_roll_joint": 0.0},
)


@pytest.fixture(scope="module")
def robot() -> Iterator[tuple[Sim, HSR]]:
    with Sim.load("dining_table", "mug") as sim:
        yield sim, HSR(sim)


def _exact(sim: Sim, spec: LaserSpec | None = None) -> LaserScan:
    """A noise-free scan of the current state (a laser of its own, no HSR)."""
    spec = LaserSpec(range_noise_std_m=0.0) if spec is None else spec
    laser = BaseLaser(sim.model, spec)
    return laser.scan(sim.data, np.random.default_rng(0), time_s=sim.time_s)


def _ray_box_m(
    origin: tuple[float, float],
    bearing: NDArray[np.float64],
    centre: tuple[float, float],
) -> NDArray[np.float64]:
    """Distance along each level beam to an axis-aligned leg square (inf: miss)."""
    d = np.column_stack((np.cos(bearing), np.sin(bearing)))
    t_near = np.full(len(bearing), -np.inf)
    t_far = np.full(len(bearing), np.inf)
    for k in range(2):
        lo, hi = centre[k] - LEG_HALF_M, centre[k] + LEG_HALF_M
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (lo - origin[k]) / d[:, k], (hi - origin[k]) / d[:, k]
        parallel = d[:, k] == 0.0
        inside = lo <= origin[k] <= hi
        t1 = np.where(parallel, -np.inf if inside else np.inf, t1)
        t2 = np.where(parallel, np.inf, t2)  # outside: t_near = inf, a miss
        t_near = np.maximum(t_near, np.minimum(t1, t2))
        t_far = np.minimum(t_far, np.maximum(t1, t2))
    hit = (t_near <= t_far) & (t_near >= 0.0)
    return np.where(hit, t_near, np.inf)


def _expected_ranges_m(
    scan: LaserScan, legs: tuple[tuple[float, float], ...] = LEGS
) -> NDArray[np.float64]:
    """The table legs' ranges along the scan's beams, from its sensor pose."""
    origin = (scan.sensor_x_m, scan.sensor_y_m)
    bearing = scan.sensor_yaw_rad + scan.angles_rad
    ranges: NDArray[np.float64] = np.min(
        [_ray_box_m(origin, bearing, c) for c in legs], axis=0
    )
    return ranges


def _leg_bearings_rad(
    scan: LaserScan, centre: tuple[float, float]
) -> tuple[float, float]:
    """Bearing interval a leg covers in the sensor frame (legs are small).

    About the leg centre's bearing in (-pi, pi], so a leg straight behind the
    sensor gives an interval around +-pi, not one across the whole circle.
    """

    def bearing(x: float, y: float) -> float:
        return math.atan2(y - scan.sensor_y_m, x - scan.sensor_x_m)

    middle = math.remainder(bearing(*centre) - scan.sensor_yaw_rad, math.tau)
    rel = [
        middle
        + math.remainder(
            bearing(centre[0] + sx * LEG_HALF_M, centre[1] + sy * LEG_HALF_M)
            - bearing(*centre),
            math.tau,
        )
        for sx in (-1, 1)
        for sy in (-1, 1)
    ]
    return min(rel), max(rel)


def _robot_hits(sim: Sim) -> NDArray[np.bool_]:
    """Beams that a plain cast (only base_link left out) ends on a robot geom."""
    m, d = sim.model, sim.data
    spec = LaserSpec()
    site = m.site(LASER_SITE).id
    yaw = math.atan2(d.site_xmat[site][3], d.site_xmat[site][0])
    bearing = yaw + spec.angles_rad()
    vec = np.column_stack((np.cos(bearing), np.sin(bearing), 0.0 * bearing)).ravel()
    geomid = np.zeros(spec.n_beams, dtype=np.int32)
    dist = np.zeros(spec.n_beams)
    mujoco.mj_multiRay(
        m,
        d,
        d.site_xpos[site].copy(),
        vec,
        None,
        True,
        m.body(ROBOT_ROOT).id,
        geomid,
        dist,
        None,
        spec.n_beams,
        spec.range_max_m,
    )
    root = m.body(ROBOT_ROOT).id
    on_robot: NDArray[np.bool_] = (geomid >= 0) & (
        m.body_rootid[m.geom_bodyid[np.maximum(geomid, 0)]] == root
    )
    return on_robot


# ----------------------------------------------------------------- the scan
def test_a_scan_has_721_beams_over_the_field_from_the_sensor_site(
    robot: tuple[Sim, HSR],
) -> None:
    sim, hsr = robot
    sim.reset(1)
    sim.advance(0.1)
    scan = hsr.laser_scan()
    assert scan.time_s == pytest.approx(0.1)
    assert scan.angles_rad.shape == scan.ranges_m.shape == (721,)
    assert (scan.angles_rad[0], scan.angles_rad[-1]) == (-2.1, 2.1)
    np.testing.assert_allclose(np.diff(scan.angles_rad), 4.2 / 720, rtol=1e-9)
    assert hsr.laser_spec.angle_increment_rad == pytest.approx(4.2 / 720)
    # The sensor: 0.1675 m ahead of base_link at the origin, 0.1844 m up, facing +x.
    pose = (scan.sensor_x_m, scan.sensor_y_m, scan.sensor_yaw_rad)
    np.testing.assert_allclose(pose, (SENSOR_FORWARD_M, 0.0, 0.0), atol=1e-6)
    assert scan.sensor_height_m == pytest.approx(SENSOR_HEIGHT_M, abs=1e-6)
    # No return is inf, never NaN; the returns are the valid beams' points.
    assert not np.isnan(scan.ranges_m).any()
    assert 0 < np.count_nonzero(scan.valid) < 721
    assert scan.points_world().shape == (np.count_nonzero(scan.valid), 2)
    with pytest.raises(ValueError, match="read-only"):
        scan.ranges_m[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        scan.time_s = 2.0  # type: ignore[misc]


def test_the_table_legs_are_where_the_scene_puts_them(robot: tuple[Sim, HSR]) -> None:
    sim, hsr = robot
    sim.reset(1)
    exact = _exact(sim)
    expected = _expected_ranges_m(exact)
    # Noise-free: beam for beam what the table's geometry gives, misses included.
    assert np.array_equal(np.isfinite(exact.ranges_m), np.isfinite(expected))
    hit = np.isfinite(expected)
    np.testing.assert_allclose(exact.ranges_m[hit], expected[hit], atol=EXACT_TOL_M)
    # The noisy scan: the same beams return, each within the noise of the geometry.
    scan = hsr.laser_scan()
    assert np.array_equal(scan.valid, hit)
    np.testing.assert_allclose(scan.ranges_m[hit], expected[hit], atol=NOISY_TOL_M)
    # The near legs: at their bearing, at their distance, within a couple of cm.
    origin = np.array([SENSOR_FORWARD_M, 0.0])
    for centre in NEAR_LEGS:
        lo, hi = _leg_bearings_rad(scan, centre)
        on_leg = (scan.angles_rad >= lo) & (scan.angles_rad <= hi)
        assert np.count_nonzero(on_leg) >= 8
        assert scan.valid[on_leg].all()
        middle = math.atan2(centre[1], centre[0] - SENSOR_FORWARD_M)
        hits_middle = float(np.mean(scan.angles_rad[on_leg]))
        assert hits_middle == pytest.approx(
            middle, abs=hsr.laser_spec.angle_increment_rad
        )
        nearest_face_m = float(
            np.linalg.norm(np.abs(np.asarray(centre) - origin) - LEG_HALF_M)
        )
        assert float(np.min(scan.ranges_m[on_leg])) == pytest.approx(
            nearest_face_m, abs=0.02
        )
        # Each return is a point on the leg's outline.
        pts = scan.points_world()[on_leg[scan.valid]]
        off_centre = np.abs(pts - np.asarray(centre)).max(axis=1)
        np.testing.assert_allclose(off_centre, LEG_HALF_M, atol=NOISY_TOL_M)
    # Near legs 0.61 m, far legs 1.14 m away: nothing else in the room at 0.18 m.
    assert float(np.min(scan.ranges_m)) > 0.55
    assert float(np.max(scan.ranges_m[hit])) < 1.3


def test_no_return_is_closer_than_range_min(robot: tuple[Sim, HSR]) -> None:
    sim, hsr = robot
    sim.reset(1)
    # The mug held in the scan plane right against the laser's window: its wall
    # is 2 cm from the sensor, inside the housing's 4 cm.
    adr = sim.index.qpos_adr(f"{sim.scene.object_body}_joint")
    mug_radius_m = 0.04
    sim.data.qpos[adr : adr + 7] = (SENSOR_FORWARD_M + 0.02 + mug_radius_m, 0.0, 0.16,
                                     1.0, 0.0, 0.0, 0.0)  # fmt: skip
    sim.forward()
    scan = hsr.laser_scan()
    ahead = np.abs(scan.angles_rad) < 0.1
    assert not scan.valid[ahead].any()
    assert float(np.min(scan.ranges_m)) >= hsr.laser_spec.range_min_m
    # Farther off, at 0.30 m, the same mug returns where its wall is: free bodies
    # are seen.
    sim.data.qpos[adr] = SENSOR_FORWARD_M + 0.30 + mug_radius_m
    sim.forward()
    exact = _exact(sim)
    assert float(np.min(exact.ranges_m[ahead])) == pytest.approx(0.30, abs=2e-3)
    assert exact.valid[np.abs(exact.angles_rad) < 0.05].all()
    # A longer minimum hides the near legs, never reports them short.
    sim.reset(1)
    far_only = _exact(sim, LaserSpec(range_noise_std_m=0.0, range_min_m=0.8))
    expected = _expected_ranges_m(far_only, FAR_LEGS)
    assert np.array_equal(far_only.valid, np.isfinite(expected))
    assert float(np.min(far_only.ranges_m)) >= 0.8


@pytest.mark.parametrize("arm", ARM_IN_THE_PLANE)
def test_no_beam_returns_from_the_robot(
    robot: tuple[Sim, HSR], arm: dict[str, float]
) -> None:
    sim, hsr = robot
    sim.reset(1)
    sim.set_robot_configuration({"arm_lift_joint": 0.0, **arm})
    crossing = _robot_hits(sim)
    # The arm is really in the plane: a plain cast would report it.
    assert np.count_nonzero(crossing) >= 20
    exact = _exact(sim)
    expected = _expected_ranges_m(exact)
    # The robot is transparent: beam for beam the table alone, the legs behind the
    # hand included.
    assert np.array_equal(exact.valid, np.isfinite(expected))
    hit = np.isfinite(expected)
    np.testing.assert_allclose(exact.ranges_m[hit], expected[hit], atol=EXACT_TOL_M)
    # Nothing returns inside the robot's footprint (the base disc, r = 0.22 m).
    scan = hsr.laser_scan()
    assert (np.linalg.norm(scan.points_world(), axis=1) > 0.3).all()


def test_the_arm_hiding_a_leg_does_not_hide_it_from_the_laser(
    robot: tuple[Sim, HSR],
) -> None:
    sim, _ = robot
    sim.reset(1)
    sim.set_robot_configuration({"arm_lift_joint": 0.0, **ARM_IN_THE_PLANE[1]})
    crossing = _robot_hits(sim)
    scan = _exact(sim)
    lo, hi = _leg_bearings_rad(scan, NEAR_LEGS[0])
    behind_arm = crossing & (scan.angles_rad >= lo) & (scan.angles_rad <= hi)
    assert np.count_nonzero(behind_arm) >= 5
    expected = _expected_ranges_m(scan)
    np.testing.assert_allclose(
        scan.ranges_m[behind_arm], expected[behind_arm], atol=EXACT_TOL_M
    )


# ---------------------------------------------------------------- the field
@pytest.mark.parametrize(
    ("turn_deg", "legs_seen"),
    # 160 and -160 deg: a near leg 0.007 rad beyond the field's edge; 140 deg: a
    # far leg 0.001 rad inside it, on the last beam.
    [
        (180.0, 0),
        (160.0, 0),
        (150.0, 1),
        (140.0, 2),
        (120.0, 2),
        (-130.0, 2),
        (-160.0, 0),
    ],
)
def test_the_table_behind_the_robot_shows_only_within_the_field(
    robot: tuple[Sim, HSR], turn_deg: float, legs_seen: int
) -> None:
    sim, _ = robot
    sim.reset(1)
    yaw = math.radians(turn_deg)
    sim.set_robot_configuration({"odom_t": yaw})
    scan = _exact(sim)
    np.testing.assert_allclose(
        (scan.sensor_x_m, scan.sensor_y_m, scan.sensor_yaw_rad),
        (SENSOR_FORWARD_M * math.cos(yaw), SENSOR_FORWARD_M * math.sin(yaw), yaw),
        atol=1e-6,
    )
    seen = 0
    for centre in LEGS:
        lo, hi = _leg_bearings_rad(scan, centre)
        on_leg = (scan.angles_rad >= lo) & (scan.angles_rad <= hi)
        in_field = lo <= 2.1 and hi >= -2.1
        # A leg behind the robot returns exactly when part of it is in +-2.1 rad.
        assert on_leg.any() == in_field
        seen += int(in_field)
    # 180 deg: the whole table behind, out of the field (a full circle would see it).
    assert seen == legs_seen
    assert scan.valid.any() == (legs_seen > 0)
    expected = _expected_ranges_m(scan)
    assert np.array_equal(scan.valid, np.isfinite(expected))
    hit = np.isfinite(expected)
    np.testing.assert_allclose(scan.ranges_m[hit], expected[hit], atol=EXACT_TOL_M)


# ---------------------------------------------------------------- the noise
def test_the_same_seed_gives_the_same_scan_another_seed_other_noise(
    robot: tuple[Sim, HSR],
) -> None:
    sim, hsr = robot
    hsr.seed_sensing(2)
    sim.reset(1)
    first = hsr.laser_scan().ranges_m
    second = hsr.laser_scan().ranges_m  # the stream moves on: new noise
    sim.reset(1)  # a reset restarts the stream from its seed
    assert np.array_equal(hsr.laser_scan().ranges_m, first)
    hit = np.isfinite(first)
    assert np.array_equal(np.isfinite(second), hit)
    assert not np.array_equal(second[hit], first[hit])
    hsr.seed_sensing(np.random.SeedSequence(11))
    seeded = hsr.laser_scan().ranges_m
    hsr.seed_sensing(np.random.SeedSequence(11))
    assert np.array_equal(hsr.laser_scan().ranges_m, seeded)
    hsr.seed_sensing(np.random.SeedSequence(12))
    other = hsr.laser_scan().ranges_m
    assert not np.array_equal(other[hit], seeded[hit])
    # The noise is 1 cm Gaussian about the exact range, different per seed.
    exact = _exact(sim).ranges_m
    a, b = first[hit] - exact[hit], other[hit] - exact[hit]
    for residual in (a, b):
        assert 0.006 < float(np.std(residual)) < 0.014
        assert abs(float(np.mean(residual))) < 0.006
    assert abs(float(np.corrcoef(a, b)[0, 1])) < 0.4
    hsr.seed_sensing(0)


def test_the_laser_stream_is_its_own_child_of_the_sensing_seed() -> None:
    trial = np.random.SeedSequence(7)
    sensing = trial.spawn(3)[2]
    laser = laser_seed_sequence(sensing)
    assert laser.entropy == 7 and laser.spawn_key == (2, LASER_STREAM_KEY)
    # Derived without spawning: the caller's own children stay as they were.
    assert sensing.n_children_spawned == 0
    assert laser_seed_sequence(5).spawn_key == (LASER_STREAM_KEY,)
    assert laser_seed_sequence(5).entropy == 5
    draw = np.random.default_rng(laser).random(4)
    assert not np.array_equal(draw, np.random.default_rng(sensing).random(4))


def test_scans_leave_the_depth_noise_as_it_was(robot: tuple[Sim, HSR]) -> None:
    sim, hsr = robot
    hsr.seed_sensing(np.random.SeedSequence(11))
    sim.reset(1)
    cam = hsr.spec.camera
    # The depth noise still draws from the seed itself, as before the laser.
    _, rendered = sim.renderers.render_rgbd(
        sim.data, CAMERA_NAME, width=cam.width_px, height=cam.height_px
    )
    by_hand = apply_depth_model(
        rendered,
        hsr.camera_intrinsics,
        cam.depth_model,
        np.random.default_rng(np.random.SeedSequence(11)),
        depth_range_m=cam.depth_range_m,
    )
    frame = hsr.rgbd().depth_m
    assert np.array_equal(frame, by_hand)
    # Scans in between shift neither the next frame nor the next scan.
    sim.reset(1)
    scan = hsr.laser_scan().ranges_m
    hsr.laser_scan()
    assert np.array_equal(hsr.rgbd().depth_m, frame)
    sim.reset(1)
    hsr.rgbd()
    assert np.array_equal(hsr.laser_scan().ranges_m, scan)
    hsr.seed_sensing(0)


# ---------------------------------------------------------------- the spec
@pytest.mark.parametrize(
    "bad",
    [
        {"n_beams": 1},
        {"angle_min_rad": 1.0, "angle_max_rad": -1.0},
        {"range_min_m": 2.0, "range_max_m": 1.0},
        {"range_min_m": -0.1},
        {"range_noise_std_m": -0.01},
    ],
)
def test_a_spec_that_cannot_scan_is_refused(bad: dict[str, float]) -> None:
    with pytest.raises(ValueError):
        LaserSpec(**bad)  # type: ignore[arg-type]


def test_the_default_spec_is_the_hokuyo_ust_20lx() -> None:
    spec = LaserSpec()
    assert (spec.n_beams, spec.angle_min_rad, spec.angle_max_rad) == (721, -2.1, 2.1)
    assert (spec.range_min_m, spec.range_max_m) == (0.05, 60.0)
    assert spec.range_noise_std_m == NOISE_STD_M
    assert spec.site == LASER_SITE == "base_range_sensor_link"


def test_a_missing_site_is_named(robot: tuple[Sim, HSR]) -> None:
    sim, _ = robot
    with pytest.raises(KeyError, match="no_such_site"):
        BaseLaser(sim.model, LaserSpec(site="no_such_site"))
