"""Grasp approaches: the shipped files, their errors, and the pose each one gives."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from common.errors import ConfigError, UnknownNameError
from skills.approach import (
    SIDEWAYS_GRASP_IN_BASE,
    Applicability,
    ApproachSpec,
    GraspPointRule,
    Orientation,
    applicable,
    available_approaches,
    grasp_point,
    grasp_rotation,
    load_approach,
    load_approaches,
)
from world.perception import Detection
from world.perception.box import OrientedBox
from world.perception.plane import Plane
from world.rotations import rotation_z

TABLE_M = 0.74
FORWARD = np.array([1.0, 0.0, 0.0])  # the approach axis: along the world's x


def _seen(size: tuple[float, float, float], yaw: float = 0.0) -> Detection:
    """A detection of a box of ``size`` standing on the table at (0.6, 0, top)."""
    centre = np.array([0.6, 0.0, TABLE_M + 0.5 * size[2]])
    return Detection(
        time_s=0.0,
        position_world=centre.copy(),
        centroid_world=centre - np.array([0.02, 0.0, -0.01]),
        box=OrientedBox(
            center_world=centre, size_m=np.array(size, dtype=float), yaw_rad=yaw
        ),
        table_height_m=TABLE_M,
        plane=Plane(
            normal_world=np.array([0.0, 0.0, 1.0]),
            offset_m=TABLE_M,
            n_inliers=1,
            rms_m=0,
        ),
        correction="none",
        n_points=100,
        label=None,
        score=1.0,
        n_candidates=1,
        points_world=np.zeros((0, 3)),
        rgb=np.zeros((0, 3), dtype=np.uint8),
    )


def test_the_shipped_approaches_load_and_cover_three_orientations() -> None:
    names = available_approaches()
    assert {"sideways", "sideways_wall", "top_down", "angled", "rim"} <= set(names)
    specs = load_approaches()
    assert [s.name for s in specs] == list(names)
    assert {s.orientation for s in specs} == set(Orientation)


def test_an_unknown_approach_lists_the_valid_ones() -> None:
    with pytest.raises(UnknownNameError, match="top_down"):
        load_approach("top_dwn")


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("name: bad\norientation: diagonal\nprimitives: {any: p}\n", "orientation"),
        ("name: bad\norientation: angled\nprimitives: {any: p}\n", "pitch_deg"),
        (
            "name: bad\norientation: top_down\npitch_deg: 30\nprimitives: {any: p}\n",
            "60",
        ),
        ("name: bad\norientation: sideways\nprimitives: {}\n", "primitives"),
        ("name: other\norientation: sideways\nprimitives: {any: p}\n", "differs"),
        (
            "name: bad\norientation: sideways\nprimitives: {any: p}\nofset_m: 1\n",
            "ofset_m",
        ),
    ],
)
def test_a_malformed_approach_file_names_the_problem(
    tmp_path: Path, text: str, says: str
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match=says) as info:
        load_approach(path)
    assert str(path) in str(info.value)


def test_sideways_is_the_fixed_orientation_of_the_paper() -> None:
    spec = load_approach("sideways")
    yaw = 0.3
    R = grasp_rotation(spec, _seen((0.08, 0.06, 0.1), yaw=1.0), yaw)
    np.testing.assert_allclose(R, rotation_z(yaw) @ SIDEWAYS_GRASP_IN_BASE, atol=1e-12)


@pytest.mark.parametrize("box_yaw", [-1.2, -0.4, 0.0, 0.7, 1.5])
def test_top_down_points_down_and_closes_across_the_short_side(box_yaw: float) -> None:
    spec = load_approach("top_down")
    base_yaw = 0.2
    R = grasp_rotation(spec, _seen((0.10, 0.05, 0.03), yaw=box_yaw), base_yaw)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    # The palm down, tilted forward by the file's pitch.
    assert R[2, 2] == pytest.approx(-math.sin(spec.pitch_rad))
    assert spec.pitch_rad >= math.radians(60.0)
    long_axis = np.array([math.cos(box_yaw), math.sin(box_yaw), 0.0])
    assert abs(R[:, 1] @ long_axis) < 1e-12  # the fingers close across it
    # The hand is turned at most a quarter turn from the heading.
    hand_yaw = math.atan2(R[1, 2], R[0, 2])
    assert abs(math.remainder(hand_yaw - base_yaw, 2 * math.pi)) <= math.pi / 2 + 1e-9


def test_angled_tilts_the_approach_axis_down_by_its_pitch() -> None:
    spec = load_approach("rim")
    R = grasp_rotation(spec, _seen((0.16, 0.16, 0.06)), 0.0)
    pitch = math.radians(spec.pitch_deg)
    np.testing.assert_allclose(
        R[:, 2], [math.cos(pitch), 0.0, -math.sin(pitch)], atol=1e-12
    )


def test_what_applies_follows_what_was_seen() -> None:
    specs = load_approaches(["sideways", "sideways_wall", "top_down", "rim"])
    sponge = _seen((0.09, 0.06, 0.014), yaw=1.5)
    kept, why = applicable(specs, sponge, "high", 0.0)
    assert [s.name for s in kept] == ["top_down"]
    assert "cm high" in why["sideways"]
    bowl = _seen((0.16, 0.16, 0.06))
    kept, why = applicable(specs, bowl, "high", 0.0)
    assert [s.name for s in kept] == [
        "sideways_wall",
        "rim",
    ]  # its near wall, or the rim
    assert "across the fingers" in why["sideways"]  # too wide to close around
    assert "across the fingers" in why["top_down"]
    mug = _seen((0.09, 0.08, 0.10))
    kept, why = applicable(specs, mug, "low", 0.0)
    assert [s.name for s in kept] == ["sideways", "top_down"]
    assert "across the fingers, needs at least" in why["sideways_wall"]
    # A box deeper than the opening but narrow across the fingers (the cookies
    # box turned to show its narrow side) is for the fingers to close around.
    cookies = _seen((0.158, 0.06, 0.21), yaw=0.0)
    kept, why = applicable(specs, cookies, "high", 0.0)
    assert [s.name for s in kept] == ["sideways"]
    assert "6.0 cm across the fingers, needs at least" in why["sideways_wall"]


def test_a_box_turned_across_is_too_wide_for_a_width_limit() -> None:
    spec = ApproachSpec(
        name="narrow",
        orientation=Orientation.SIDEWAYS,
        primitives={"any": "p"},  # type: ignore[dict-item]
        when=Applicability(max_width_m=0.125),
    )
    cookies = _seen((0.20, 0.05, 0.15), yaw=0.0)  # long side across the robot's view
    kept, why = applicable([spec], cookies, "high", math.pi / 2)
    assert not kept and "across the fingers" in why["narrow"]
    kept, _ = applicable([spec], cookies, "high", 0.0)  # narrow side facing
    assert kept


def test_grasp_point_rules() -> None:
    seen = _seen((0.10, 0.06, 0.05))
    base = np.array([0.0, 0.0])
    spec = load_approach("top_down")
    top = TABLE_M + 0.05
    np.testing.assert_allclose(
        grasp_point(spec, seen, base, FORWARD),
        [0.6, 0.0, top - spec.depth_m],
        atol=1e-12,
    )
    rim = load_approach("rim")
    point = grasp_point(rim, seen, base, FORWARD)
    np.testing.assert_allclose(point, [0.6 - 0.03, 0.0, top - rim.depth_m], atol=1e-12)
    centroid = ApproachSpec(
        name="c",
        orientation=Orientation.SIDEWAYS,
        primitives={"any": "p"},  # type: ignore[dict-item]
        grasp_point=GraspPointRule.VISIBLE_CENTROID,
        min_height_above_table_m=0.04,
    )
    point = grasp_point(centroid, seen, base, FORWARD)
    assert point[0] == pytest.approx(0.58)
    assert point[2] == pytest.approx(TABLE_M + 0.04)  # kept off the table


def test_the_box_centre_stays_within_reach_of_the_fingers_behind_the_near_face() -> (
    None
):
    def centre_rule(max_depth: float | None) -> ApproachSpec:
        return ApproachSpec(
            name="c",
            orientation=Orientation.SIDEWAYS,
            primitives={"any": "p"},  # type: ignore[dict-item]
            grasp_point=GraspPointRule.BOX_CENTRE,
            max_depth_m=max_depth,
        )

    base = np.array([0.0, 0.0])
    # 0.16 m deep along the approach (its long side along x): the centre is 8 cm
    # behind the near face at x = 0.52; the limit keeps the grasp 4.5 cm behind it.
    deep = _seen((0.16, 0.06, 0.20))
    assert grasp_point(centre_rule(None), deep, base, FORWARD)[0] == pytest.approx(0.6)
    point = grasp_point(centre_rule(0.045), deep, base, FORWARD)
    np.testing.assert_allclose(point, [0.52 + 0.045, 0.0, TABLE_M + 0.1], atol=1e-12)
    # The same box turned a quarter: 6 cm deep, the centre 3 cm in, no change.
    turned = _seen((0.16, 0.06, 0.20), yaw=math.pi / 2)
    np.testing.assert_allclose(
        grasp_point(centre_rule(0.045), turned, base, FORWARD),
        [0.6, 0.0, TABLE_M + 0.1],
        atol=1e-12,
    )
    # An approach along the world's y meets the same deep box on its 6 cm side.
    sideways = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(
        grasp_point(centre_rule(0.02), deep, base, sideways),
        [0.6, -0.01, TABLE_M + 0.1],
        atol=1e-12,
    )
    # Straight down: no depth into the box to limit.
    down = np.array([0.0, 0.0, -1.0])
    assert grasp_point(centre_rule(0.01), deep, base, down)[0] == pytest.approx(0.6)


def test_every_shipped_approach_names_primitives_of_the_library() -> None:
    from primitives import PrimitiveLibrary

    library = PrimitiveLibrary.load()
    for spec in load_approaches():
        for surface, name in spec.primitives.items():
            dmp = library.primitive(name)  # raises for an unknown name
            assert set(("x", "y", "z")) <= set(dmp.dims), (spec.name, surface)
