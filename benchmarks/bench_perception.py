"""Perception's centroid error against the referee, eq. (8) beside the correction.

Every object on both tables, 20 seeded placements each (the trials' own placement
distribution): the robot at its start pose looks at the table (head pointed by
:func:`world.perception.look_at`), one head RGB-D frame is taken, and two
perceptions detect the object in it:

* ``eq8``: the paper's centroid, the mean of the visible points;
* ``extent``: the centre of the standing box fitted to those points.

The reference is the centre of the object's bounding box in its own frame (from
its object file), posed by the referee's ``T_world_object``; only this benchmark
reads the referee, perception never does. Printed: mean and 95th percentile of the
3-D error, its mean x/z components (x points away from the robot, z up: the
visible-surface bias), the ratio of the two estimators, and milliseconds per
detection (the detect call only, rendering excluded); "miss" counts frames with
no detection, "extra" detections that found more than the one object.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world import HSR, HSRKinematics, Sim, available_objects, load_scene_spec
from world.perception import (
    NotDetected,
    Perception,
    PerceptionParams,
    look_at,
    table_view_target,
)
from world.referee import Referee
from world.scene.objects import ObjectSpec
from world.scene.shapes import Primitive, expand_shape

SCENES = ("dining_table", "coffee_table")
SEEDS = range(20)
#: Head settling time after the look-at command [s].
SETTLE_S = 1.0


@dataclass(frozen=True, slots=True)
class _Errors:
    eq8: NDArray[np.float64]  # (n, 3) [m]
    extent: NDArray[np.float64]
    ms: NDArray[np.float64]  # (n, 2): eq8, extent
    missed: int
    extra: int  # detections that found more than the one object


def _corners(p: Primitive) -> NDArray[np.float64]:
    """Points whose bounding box is the primitive's, in the object frame."""
    if p.type == "sphere":
        half = np.full(3, p.size[0])
    elif p.type == "cylinder":
        half = np.array([p.size[0], p.size[0], p.size[1]])
    else:
        half = np.asarray(p.size)
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    w, x, y, z = p.quat
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    return np.asarray((signs * half) @ R.T + np.asarray(p.pos))


def box_centre_in_object(obj: ObjectSpec) -> NDArray[np.float64]:
    """Centre of the object's bounding box in its own frame, (3,) [m]."""
    pts = np.vstack([_corners(p) for p in expand_shape(obj.shape)])
    return np.asarray(0.5 * (pts.min(axis=0) + pts.max(axis=0)))


def measure(scene: str, obj: str, kinematics: HSRKinematics) -> _Errors:
    eq8 = Perception(PerceptionParams(correction="none"))
    extent = Perception(PerceptionParams(correction="extent"))
    spec = load_scene_spec(scene)
    target = table_view_target(spec)
    errors: dict[str, list[NDArray[np.float64]]] = {"eq8": [], "extent": []}
    ms: list[list[float]] = []
    missed = extra = 0
    with Sim.load(scene, obj) as sim:
        hsr, referee = HSR(sim), Referee(sim)
        centre = np.append(box_centre_in_object(sim.scene.obj), 1.0)
        for seed in SEEDS:
            sim.reset(seed)
            look_at(hsr, kinematics, target)
            sim.advance(SETTLE_S)
            frame = hsr.rgbd()
            truth = (referee.object_pose() @ centre)[:3]
            row = []
            for name, perception in (("eq8", eq8), ("extent", extent)):
                start = time.perf_counter()
                result = perception.detect(frame, rng=np.random.default_rng(seed))
                row.append(1000.0 * (time.perf_counter() - start))
                if isinstance(result, NotDetected):
                    missed += 1
                    continue
                errors[name].append(result.position_world - truth)
                extra += result.n_candidates > 1
            ms.append(row)
    return _Errors(
        eq8=np.array(errors["eq8"]).reshape(-1, 3),
        extent=np.array(errors["extent"]).reshape(-1, 3),
        ms=np.array(ms),
        missed=missed,
        extra=extra,
    )


def _stats(e: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """Mean and p95 of |e| [mm], mean x and z components [mm]."""
    norm = np.linalg.norm(e, axis=1)
    return (
        1000 * float(norm.mean()),
        1000 * float(np.percentile(norm, 95)),
        1000 * float(e[:, 0].mean()),
        1000 * float(e[:, 2].mean()),
    )


def main() -> None:
    kinematics = HSRKinematics()
    header = (
        f"{'table':13s} {'object':15s} | {'eq8 mean':>8s} {'p95':>6s} {'x':>6s} "
        f"{'z':>6s} | {'extent':>8s} {'p95':>6s} {'x':>6s} {'z':>6s} | "
        f"{'ratio':>5s} {'ms':>5s} miss extra"
    )
    print("centroid error [mm] over", len(SEEDS), "placements; ratio = eq8 / extent")
    print(header)
    print("-" * len(header))
    totals: dict[str, list[_Errors]] = {s: [] for s in SCENES}
    for scene in SCENES:
        for obj in available_objects():
            r = measure(scene, obj, kinematics)
            totals[scene].append(r)
            a, b = _stats(r.eq8), _stats(r.extent)
            print(
                f"{scene:13s} {obj:15s} | {a[0]:8.1f} {a[1]:6.1f} {a[2]:6.1f} "
                f"{a[3]:6.1f} | {b[0]:8.1f} {b[1]:6.1f} {b[2]:6.1f} {b[3]:6.1f} | "
                f"{a[0] / b[0]:5.1f} {r.ms.mean():5.1f} {r.missed:4d} {r.extra:5d}",
                flush=True,
            )
    print("-" * len(header))
    everything = [r for s in SCENES for r in totals[s]]
    for label, group in [*((s, totals[s]) for s in SCENES), ("all", everything)]:
        eq8 = np.vstack([r.eq8 for r in group])
        ext = np.vstack([r.extent for r in group])
        ms = np.vstack([r.ms for r in group])
        a, b = _stats(eq8), _stats(ext)
        print(
            f"{label:13s} {'(all objects)':15s} | {a[0]:8.1f} {a[1]:6.1f} "
            f"{a[2]:6.1f} {a[3]:6.1f} | {b[0]:8.1f} {b[1]:6.1f} {b[2]:6.1f} "
            f"{b[3]:6.1f} | {a[0] / b[0]:5.1f} {ms.mean():5.1f} "
            f"{sum(r.missed for r in group):4d} {sum(r.extra for r in group):5d}"
        )
    ms_all = np.vstack([r.ms for r in everything])
    print(
        f"ms per detection: eq8 {ms_all[:, 0].mean():.1f} (p95 "
        f"{np.percentile(ms_all[:, 0], 95):.1f}), extent {ms_all[:, 1].mean():.1f} "
        f"(p95 {np.percentile(ms_all[:, 1], 95):.1f}); pixel stride "
        f"{PerceptionParams().pixel_stride}"
    )


if __name__ == "__main__":
    main()
