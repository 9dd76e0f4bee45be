"""Generate the synthetic stand-in demonstrations and learn the shipped primitives.

Until the real demonstrations are recorded through the simulated camera, Lucy
ships primitives learned from these synthetic ones. Each CSV says so in its header
(``# synthetic: true``), and so does every primitive learned from it, so that both
can be found and replaced. Run from the checkout root::

    .venv/bin/python docs/primitives/make_synthetic_demos.py

It rewrites ``configs/demos/synthetic/grasp_{dining,coffee}.csv`` and, through
``lucy primitive learn``, ``configs/primitives/grasp_{dining,coffee}.yaml``.

The shapes (base frame ``base_footprint``: x forward, y left, z up, metres; Euler
angles in radians) follow the paper's sideways grasp:

* dining table (top 0.74 m): the hand comes forward 0.30 m from the pregrasp,
  stays high over the table edge, then comes slightly down (0.04 m) and levels at
  the grasp height: a concave path in the x-z plane (above the straight line);
* coffee table (top 0.42 m): a lower approach, 0.06 m down early, then forward
  level at the grasp height: a convex path (below the straight line).

Samples are taken at 30 Hz with 2 ms timing jitter, and Gaussian noise of 1 mm
on positions and 5 mrad on angles, as a marker board tracked by the head camera.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

ROOT = Path(__file__).resolve().parents[2]
DEMOS = ROOT / "configs" / "demos" / "synthetic"
PRIMITIVES = ROOT / "configs" / "primitives"

RATE_HZ = 30.0
JITTER_S = 0.002
POSITION_NOISE_M = 0.001
ANGLE_NOISE_RAD = 0.005
#: The fixed sideways grasp orientation (roll, pitch, yaw) of the board [rad].
ORIENTATION_RAD = (-1.5708, 0.0, 0.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class Approach:
    """One synthetic approach: pregrasp start, grasp goal, vertical profile."""

    name: str
    description: str
    start_m: tuple[float, float, float]
    goal_m: tuple[float, float, float]
    duration_s: float
    profile: str  # "concave" or "convex"
    seed: int


APPROACHES = (
    Approach(
        name="grasp_dining",
        description=(
            "SYNTHETIC stand-in for a sideways grasp approach at the dining table "
            "(top 0.74 m): forward 0.30 m, high over the edge, then slightly down "
            "and level (concave in x-z)"
        ),
        start_m=(0.32, 0.06, 0.84),
        goal_m=(0.62, 0.08, 0.80),
        duration_s=6.0,
        profile="concave",
        seed=3,
    ),
    Approach(
        name="grasp_coffee",
        description=(
            "SYNTHETIC stand-in for a sideways grasp approach at the coffee table "
            "(top 0.42 m): down early, then forward level at the grasp height "
            "(convex in x-z)"
        ),
        start_m=(0.30, 0.03, 0.53),
        goal_m=(0.58, 0.05, 0.47),
        duration_s=6.0,
        profile="convex",
        seed=4,
    ),
)


def progress(s: NDArray[np.float64]) -> NDArray[np.float64]:
    """Minimum-jerk progress in [0, 1]: zero velocity and acceleration at both ends."""
    return np.asarray(10 * s**3 - 15 * s**4 + 6 * s**5)


def smoothstep(s: NDArray[np.float64]) -> NDArray[np.float64]:
    """Cubic ease in [0, 1] with zero slope at both ends."""
    return np.asarray(3 * s**2 - 2 * s**3)


def path(approach: Approach, t: NDArray[np.float64]) -> NDArray[np.float64]:
    """The noise-free motion at times ``t``, shape ``(n, 6)``."""
    s = progress(np.clip(t / approach.duration_s, 0.0, 1.0))
    start = np.array(approach.start_m)
    goal = np.array(approach.goal_m)
    xy = start[:2] + (goal[:2] - start[:2]) * s[:, None]
    # Fraction of the height change done: late for concave, early for convex.
    if approach.profile == "concave":
        done = smoothstep(s) ** 2
    else:
        done = 1.0 - (1.0 - smoothstep(s)) ** 2
    z = start[2] + (goal[2] - start[2]) * done
    angles = np.broadcast_to(ORIENTATION_RAD, (t.size, 3))
    return np.column_stack([xy, z, angles])


def sample(approach: Approach) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Noisy 30 Hz samples of the approach, with its seed."""
    rng = np.random.default_rng(approach.seed)
    n = int(approach.duration_s * RATE_HZ) + 1
    t = np.arange(n) / RATE_HZ + rng.uniform(-JITTER_S, JITTER_S, n)
    t[0], t[-1] = 0.0, approach.duration_s
    y = path(approach, t)
    noise = np.concatenate(
        [
            rng.normal(0.0, POSITION_NOISE_M, (n, 3)),
            rng.normal(0.0, ANGLE_NOISE_RAD, (n, 3)),
        ],
        axis=1,
    )
    return t, y + noise


def write_csv(approach: Approach, target: Path) -> None:
    """Write one demonstration with its provenance header."""
    t, y = sample(approach)
    lines = [
        "# synthetic: true",
        f"# description: {approach.description}",
        "# frame: base_footprint",
        "# generator: docs/primitives/make_synthetic_demos.py",
        f"# seed: {approach.seed}",
        f"# noise: {POSITION_NOISE_M} m, {ANGLE_NOISE_RAD} rad at {RATE_HZ} Hz",
        "# replace: record a real demonstration (docs/primitives.md) and re-learn",
        "t,x,y,z,roll,pitch,yaw",
    ]
    lines += [
        ",".join(f"{v:.6f}" for v in (ti, *yi)) for ti, yi in zip(t, y, strict=True)
    ]
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")


def main() -> int:
    """Write the demonstrations and learn the primitives; return the exit code."""
    sys.path.insert(0, str(ROOT))
    from executive.cli import main as lucy

    DEMOS.mkdir(parents=True, exist_ok=True)
    for approach in APPROACHES:
        csv = DEMOS / f"{approach.name}.csv"
        write_csv(approach, csv)
        print(f"wrote {csv.relative_to(ROOT)}")
        code = lucy(
            [
                "primitive",
                "learn",
                str(csv),
                "--out",
                str(PRIMITIVES / f"{approach.name}.yaml"),
            ]
        )
        if code:
            return code
    return 0


if __name__ == "__main__":
    sys.exit(main())
