"""The head camera's depth model: noise, disparity steps, holes, seeds, the robot file.

Synthetic depth images (planes whose depth and incidence are known exactly) check
the pure function; one rendered scene checks that :class:`world.HSR` applies it
with its own seeded stream.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from common import ConfigError
from executive.trial import TrialStreams
from world import HSR, Sim, load_robot_spec
from world.robot.depth_model import DepthModelParams, apply_depth_model

ROBOT_FILE = Path(__file__).parents[2] / "configs" / "robots" / "hsrb.yaml"
CAMERA = load_robot_spec("hsrb").camera
K = np.array(
    [
        [CAMERA.focal_px, 0.0, 0.5 * (CAMERA.width_px - 1)],
        [0.0, CAMERA.focal_px, 0.5 * (CAMERA.height_px - 1)],
        [0.0, 0.0, 1.0],
    ]
)
SHAPE = (CAMERA.height_px, CAMERA.width_px)
RANGE_M = CAMERA.depth_range_m
PARAMS = CAMERA.depth_model

#: The measured spread matches sigma_z within this share. Sampling error over the
#: pooled ~80 000 pixels is 0.3 %; the rest is how far Sheppard's step^2 / 12
#: is from exact at these noise-to-step ratios (~1 % averaged over the step's
#: phase; one fixed depth alone can be off by 7 % at 2 m).
SIGMA_REL_TOL = 0.03
#: The ratio of the spreads at 3 m and at 1 m within this share of the model's:
#: one depth on each side, so the step's phase counts (up to 7 %, above).
GROWTH_REL_TOL = 0.1
#: The noise has no mean: |bias| below this share of sigma_z.
BIAS_REL_TOL = 0.05
#: Reported depths are f b / (k step) for an integer k: |k - round(k)| below this
#: (float32 depth near 1 m resolves k ~ 330 to ~1e-4).
STEP_INDEX_TOL = 1e-2
#: Correlation of two seeds' noise below this (sampling error over 307 200
#: pixels is ~0.002).
UNCORRELATED_TOL = 0.02
#: Neighbouring reported depths near 1 m are one step apart: 1/z differs by one
#: step of 1/(f b / step) to within this [1/m] (float32 depth).
INVERSE_DEPTH_TOL = 1e-4
#: A central patch of the image: rays within 8 deg of the optical axis, so a
#: frontal wall's incidence term is below 0.001 mm.
PATCH = (slice(170, 310), slice(250, 390))
#: Incidence margin around max_incidence_deg left out of the grazing check [deg]
#: (the normal from a float32 depth gradient is good to a small fraction of this).
ANGLE_MARGIN_DEG = 1.0


def _nguyen_sigma_m(z_m: float) -> float:
    """Nguyen, Izadi, Lovell (2012), axial noise at small incidence [m]."""
    return 0.0012 + 0.0019 * (z_m - 0.4) ** 2


def _apply(
    depth: NDArray[np.float32], seed: int = 0, params: DepthModelParams = PARAMS
) -> NDArray[np.float32]:
    return apply_depth_model(
        depth, K, params, np.random.default_rng(seed), depth_range_m=RANGE_M
    )


def _plane(normal: NDArray[np.float64], distance_m: float) -> NDArray[np.float32]:
    """Depth of the plane ``normal . X = distance`` seen by the camera, (H, W)."""
    v, u = np.mgrid[0 : SHAPE[0], 0 : SHAPE[1]].astype(np.float64)
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)])
    along = np.tensordot(normal, rays, axes=1)
    with np.errstate(divide="ignore"):
        z = np.where(along > 1e-9, distance_m / along, 0.0)
    return z.astype(np.float32)


def _incidence_deg(normal: NDArray[np.float64]) -> NDArray[np.float64]:
    """True angle between the plane's normal and each pixel's ray [deg], (H, W)."""
    v, u = np.mgrid[0 : SHAPE[0], 0 : SHAPE[1]].astype(np.float64)
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)])
    cos = np.tensordot(normal, rays, axes=1) / np.linalg.norm(rays, axis=0)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


# ------------------------------------------------------------------ noise
@pytest.mark.parametrize("z_m", [1.0, 2.0])
def test_noise_spread_at_one_and_two_metres_is_the_model(z_m: float) -> None:
    # Frontal walls at depths that cover one disparity step evenly, pooled: the
    # quantisation's share of the spread depends on where in a step a depth lies.
    step_m = z_m**2 * PARAMS.disparity_step_px / (K[0, 0] * PARAMS.baseline_m)
    residuals = []
    for i, offset in enumerate(np.linspace(0.0, step_m, 4, endpoint=False)):
        wall = np.full(SHAPE, z_m + offset, dtype=np.float32)
        out = _apply(wall, seed=i)
        assert np.all(out[PATCH] > 0.0)
        residuals.append(out[PATCH].astype(np.float64) - (z_m + offset))
    r = np.concatenate([x.ravel() for x in residuals])
    expected = _nguyen_sigma_m(z_m)
    assert float(np.std(r)) == pytest.approx(expected, rel=SIGMA_REL_TOL)
    assert abs(float(np.mean(r))) < BIAS_REL_TOL * expected


def test_noise_grows_with_the_square_of_the_distance() -> None:
    near = _apply(np.full(SHAPE, 1.0, dtype=np.float32))[PATCH] - 1.0
    far = _apply(np.full(SHAPE, 3.0, dtype=np.float32))[PATCH] - 3.0
    ratio = float(np.std(far) / np.std(near))
    expected = _nguyen_sigma_m(3.0) / _nguyen_sigma_m(1.0)
    assert ratio == pytest.approx(expected, rel=GROWTH_REL_TOL)


# ----------------------------------------------------------- quantisation
def test_reported_depths_are_whole_disparity_steps() -> None:
    # A plane tilted 40 deg: depths from ~0.8 to ~1.4 m, every step in between.
    tilt = math.radians(40.0)
    depth = _plane(np.array([0.0, -math.sin(tilt), math.cos(tilt)]), 1.0)
    out = _apply(depth)
    values = out[out > 0.0].astype(np.float64)
    assert values.size > 0.9 * out.size
    fb_per_step = K[0, 0] * PARAMS.baseline_m / PARAMS.disparity_step_px
    k = fb_per_step / values
    assert np.max(np.abs(k - np.rint(k))) < STEP_INDEX_TOL
    # Next to 1 m the reported depths are one step apart: z^2 step / (f b).
    near_1m = np.unique(values[np.abs(values - 1.0) < 0.02])
    gaps = np.diff(near_1m)
    assert gaps.size > 5
    expected_gap = 1.0 / fb_per_step
    inverse_gaps = gaps / (near_1m[1:] * near_1m[:-1])  # 1/z_a - 1/z_b
    assert np.all(np.abs(inverse_gaps - expected_gap) < INVERSE_DEPTH_TOL)
    # The depth step z^2 / (f b / step) at 1 m: 3.0 mm.
    assert expected_gap == pytest.approx(0.0030, abs=1e-4)


# -------------------------------------------------------------------- holes
def test_pixels_at_a_depth_edge_are_dropped_and_a_frontal_plane_kept() -> None:
    wall = np.full(SHAPE, 1.5, dtype=np.float32)
    wall[200:280, 280:360] = 1.0  # a box face 0.5 m in front of the wall
    out = _apply(wall)
    w = PARAMS.edge_width_px
    assert w >= 1
    # The box's outline, w pixels deep on each side, has no depth ...
    for rows, cols in [
        (slice(220, 260), slice(280 - w, 280 + w)),  # left edge
        (slice(220, 260), slice(360 - w, 360 + w)),  # right edge
        (slice(200 - w, 200 + w), slice(300, 340)),  # top edge
        (slice(280 - w, 280 + w), slice(300, 340)),  # bottom edge
    ]:
        assert np.all(out[rows, cols] == 0.0)
    # ... and everything further from it does: box face and wall alike.
    keep = np.ones(SHAPE, dtype=bool)
    keep[200 - w - 1 : 280 + w + 1, 280 - w - 1 : 360 + w + 1] = False
    keep[200 + w + 1 : 280 - w - 1, 280 + w + 1 : 360 - w - 1] = True
    assert np.all(out[keep] > 0.0)
    # A frontal plane alone loses nothing.
    assert np.all(_apply(np.full(SHAPE, 1.2, dtype=np.float32)) > 0.0)


def test_a_step_below_the_edge_threshold_is_not_a_hole() -> None:
    wall = np.full(SHAPE, 1.0, dtype=np.float32)
    wall[:, 320:] = 1.0 - 0.5 * PARAMS.edge_jump_fraction  # 1.5 cm at 1 m
    assert np.all(_apply(wall) > 0.0)


@pytest.mark.parametrize("tilt_deg", [60.0, 80.0])
def test_grazing_pixels_are_dropped(tilt_deg: float) -> None:
    # A plane turned about the image's vertical axis: across the image its
    # incidence runs over tens of degrees around the tilt, through the limit.
    tilt = math.radians(tilt_deg)
    normal = np.array([-math.sin(tilt), 0.0, math.cos(tilt)])
    depth = _plane(normal, 0.8)
    incidence = _incidence_deg(normal)
    seen = (depth > RANGE_M[0]) & (depth < RANGE_M[1])
    seen[:, :2] = seen[:, -2:] = False  # the gradient needs a neighbour each side
    out = _apply(depth)
    limit = PARAMS.max_incidence_deg
    grazing = seen & (incidence > limit + ANGLE_MARGIN_DEG)
    facing = seen & (incidence < limit - ANGLE_MARGIN_DEG)
    assert np.all(out[grazing] == 0.0)
    assert np.all(out[facing] > 0.0)
    assert np.any(grazing) and np.any(facing)


def test_out_of_range_reads_zero() -> None:
    depth = np.full(SHAPE, 1.0, dtype=np.float32)
    depth[:, :100] = RANGE_M[1] + 1.0
    depth[:, 100:200] = 0.5 * RANGE_M[0]
    depth[0, 300] = np.nan
    depth[0, 301] = np.inf
    for params in (PARAMS, dataclasses.replace(PARAMS, enabled=False)):
        out = _apply(depth, params=params)
        assert np.all(out[:, :200] == 0.0)
        assert out[0, 300] == 0.0 and out[0, 301] == 0.0


def test_switched_off_the_depth_is_the_rendered_one_and_nothing_is_drawn() -> None:
    off = dataclasses.replace(PARAMS, enabled=False)
    tilt = math.radians(40.0)
    depth = _plane(np.array([0.0, -math.sin(tilt), math.cos(tilt)]), 1.0)
    rng = np.random.default_rng(9)
    state = rng.bit_generator.state
    out = apply_depth_model(depth, K, off, rng, depth_range_m=RANGE_M)
    assert np.array_equal(out, depth)
    assert rng.bit_generator.state == state


# -------------------------------------------------------------------- seeds
def test_the_same_seed_gives_the_same_image_another_seed_other_noise() -> None:
    wall = np.full(SHAPE, 1.3, dtype=np.float32)
    first, again, other = _apply(wall, seed=4), _apply(wall, seed=4), _apply(wall, 5)
    assert np.array_equal(first, again)
    # Different noise: uncorrelated. (Many pixels still agree: at 1.3 m the noise
    # spans about three 5 mm steps, so two draws land on the same one half the
    # time.)
    a, b = (x.astype(np.float64).ravel() - 1.3 for x in (first, other))
    assert abs(float(np.corrcoef(a, b)[0, 1])) < UNCORRELATED_TOL
    assert np.mean(first != other) > 0.3


def test_the_robot_seeds_its_sensing_stream() -> None:
    with Sim.load("dining_table", "mug") as sim:
        hsr = HSR(sim)
        sim.reset(2)
        first = hsr.rgbd().depth_m
        second = hsr.rgbd().depth_m  # the stream moves on: new noise
        sim.reset(2)  # a reset restarts the stream from its seed
        assert np.array_equal(hsr.rgbd().depth_m, first)
        assert not np.array_equal(second, first)
        hsr.seed_sensing(np.random.SeedSequence(11))
        seeded = hsr.rgbd().depth_m
        assert not np.array_equal(seeded, first)
        hsr.seed_sensing(np.random.SeedSequence(11))
        assert np.array_equal(hsr.rgbd().depth_m, seeded)
        # Only the depth is noisy: holes are a few per cent of the returns.
        returns = first > 0.0
        assert 0.3 < np.mean(returns) < 1.0


def test_the_trial_sensing_stream_is_a_third_child_of_the_trial_seed() -> None:
    streams = TrialStreams.from_seed(7)
    assert (streams.placement.spawn_key, streams.skills.spawn_key) == ((0,), (1,))
    assert streams.sensing.spawn_key == (2,)
    assert streams.sensing.entropy == 7


# --------------------------------------------------------------- robot file
def test_the_shipped_robot_file_has_the_published_parameters() -> None:
    p = load_robot_spec("hsrb").camera.depth_model
    assert p.enabled
    # Nguyen, Izadi, Lovell (2012): 1.2 mm + 1.9 mm/m^2 (z - 0.4 m)^2.
    assert (p.sigma_offset_m, p.sigma_quadratic_m_per_m2) == (0.0012, 0.0019)
    assert (p.sigma_reference_depth_m, p.sigma_angle_m) == (0.4, 0.0001)
    # PrimeSense: 1/8 px disparity steps, 7.5 cm baseline.
    assert (p.disparity_step_px, p.baseline_m) == (0.125, 0.075)
    assert 70.0 <= p.max_incidence_deg <= 85.0
    assert p.edge_width_px >= 1 and 0.0 < p.edge_jump_fraction < 0.1


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("sigma_offset_m: 0.0012", "sigma_offset_m: -0.001", "sigma_offset_m"),
        ("max_incidence_deg: 80.0", "max_incidence_deg: 95.0", "max_incidence_deg"),
        ("edge_width_px: 2", "edge_widht_px: 2", "edge_widht_px"),
    ],
)
def test_a_bad_depth_model_names_its_line(
    tmp_path: Path, old: str, new: str, key: str
) -> None:
    text = ROBOT_FILE.read_text()
    assert old in text
    path = tmp_path / "hsrb.yaml"
    path.write_text(text.replace(old, new))
    line = 1 + text[: text.index(old)].count("\n")
    with pytest.raises(ConfigError) as info:
        load_robot_spec(path)
    assert info.value.line == line
    assert key in str(info.value)
