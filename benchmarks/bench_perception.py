"""Perception's centroid error against the referee, with and without depth noise.

Every object on both tables, 20 seeded placements each (the trials' own placement
distribution): the robot at its start pose looks at the table (head pointed by
:func:`world.perception.look_at`), one head RGB-D frame is taken, and two
perceptions detect the object in it:

* ``eq8``: the paper's centroid, the mean of the visible points;
* ``extent``: the centre of the standing box fitted to those points.

Each frame is detected twice: as rendered (``clean``, the robot file's depth model
switched off) and through the robot file's depth model (``noisy``: the Xtion's
noise, disparity steps and holes, :mod:`world.robot.depth_model`), drawn from the
sensing stream a trial of that seed would use. Same scenes, placements, frames
and RANSAC seeds on both sides; only the depth differs.

The reference is the centre of the object's bounding box in its own frame (from
its object file), posed by the referee's ``T_world_object``; only this benchmark
reads the referee, perception never does. Printed: mean and 95th percentile of the
3-D error, clean and noisy side by side; the mean x/z components (x points away
from the robot, z up: the visible-surface bias) in the summaries; milliseconds per
detection (the detect call only, rendering excluded) and per depth-model frame;
"miss" counts frames with no detection, "extra" detections that found more than
the one object (clean/noisy).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world import (
    HSR,
    HSRKinematics,
    Sim,
    available_objects,
    load_robot_spec,
    load_scene_spec,
)
from world.perception import (
    NotDetected,
    Perception,
    PerceptionParams,
    look_at,
    table_view_target,
)
from world.referee import Referee
from world.robot import RobotSpec, apply_depth_model
from world.robot.readings import RGBDFrame
from world.scene.objects import ObjectSpec
from world.scene.shapes import Primitive, expand_shape

SCENES = ("dining_table", "coffee_table")
SEEDS = range(20)
#: Head settling time after the look-at command [s].
SETTLE_S = 1.0


#: The estimators and the depths they see, in the order printed.
RUNS = ("eq8 clean", "eq8 noisy", "extent clean", "extent noisy")


@dataclass(frozen=True, slots=True)
class _Errors:
    errors: dict[str, NDArray[np.float64]]  # per run: (n, 3) [m]
    ms: dict[str, NDArray[np.float64]]  # per run: (frames,) [ms] per detection
    model_ms: NDArray[np.float64]  # (frames,) [ms] per depth-model frame
    missed: dict[str, int]
    extra: dict[str, int]  # detections that found more than the one object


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


def _without_depth_model(robot: RobotSpec) -> RobotSpec:
    """The robot file with its depth model switched off (the rendered depth)."""
    off = dataclasses.replace(robot.camera.depth_model, enabled=False)
    return dataclasses.replace(
        robot, camera=dataclasses.replace(robot.camera, depth_model=off)
    )


def _sensing_rng(seed: int) -> np.random.Generator:
    """The sensing stream of a trial with this seed (``TrialStreams.sensing``)."""
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[2])


def measure(scene: str, obj: str, kinematics: HSRKinematics) -> _Errors:
    perceptions = {
        "eq8": Perception(PerceptionParams(correction="none")),
        "extent": Perception(PerceptionParams(correction="extent")),
    }
    robot = load_robot_spec("hsrb")
    camera = robot.camera
    spec = load_scene_spec(scene)
    target = table_view_target(spec)
    errors: dict[str, list[NDArray[np.float64]]] = {r: [] for r in RUNS}
    ms: dict[str, list[float]] = {r: [] for r in RUNS}
    model_ms: list[float] = []
    missed = dict.fromkeys(RUNS, 0)
    extra = dict.fromkeys(RUNS, 0)
    with Sim.load(scene, obj, robot=_without_depth_model(robot)) as sim:
        hsr, referee = HSR(sim), Referee(sim)
        centre = np.append(box_centre_in_object(sim.scene.obj), 1.0)
        for seed in SEEDS:
            sim.reset(seed)
            look_at(hsr, kinematics, target)
            sim.advance(SETTLE_S)
            clean = hsr.rgbd()
            start = time.perf_counter()
            depth = apply_depth_model(
                clean.depth_m,
                clean.K,
                camera.depth_model,
                _sensing_rng(seed),
                depth_range_m=camera.depth_range_m,
            )
            model_ms.append(1000.0 * (time.perf_counter() - start))
            frames: dict[str, RGBDFrame] = {
                "clean": clean,
                "noisy": dataclasses.replace(clean, depth_m=depth),
            }
            truth = (referee.object_pose() @ centre)[:3]
            for run in RUNS:
                estimator, depth_kind = run.split()
                start = time.perf_counter()
                result = perceptions[estimator].detect(
                    frames[depth_kind], rng=np.random.default_rng(seed)
                )
                ms[run].append(1000.0 * (time.perf_counter() - start))
                if isinstance(result, NotDetected):
                    missed[run] += 1
                    continue
                errors[run].append(result.position_world - truth)
                extra[run] += result.n_candidates > 1
    return _Errors(
        errors={r: np.array(e).reshape(-1, 3) for r, e in errors.items()},
        ms={r: np.array(m) for r, m in ms.items()},
        model_ms=np.array(model_ms),
        missed=missed,
        extra=extra,
    )


def _stats(e: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """Mean and p95 of |e| [mm], mean x and z components [mm] (NaN if none)."""
    if e.shape[0] == 0:
        return (float("nan"),) * 4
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
        f"{'table':13s} {'object':15s} | {'eq8':>5s} {'p95':>5s} {'x':>6s} "
        f"{'z':>5s} {'noisy':>5s} {'p95':>5s} | {'ext':>5s} {'p95':>5s} {'x':>6s} "
        f"{'z':>5s} {'noisy':>5s} {'p95':>5s} | {'miss':>5s} {'extra':>5s}"
    )
    print(
        f"centroid error [mm] over {len(SEEDS)} placements, on the rendered depth "
        "(mean, p95, mean x and z) and through the depth model (noisy: mean, p95);"
        " miss and extra: clean/noisy, both estimators"
    )
    print(header)
    print("-" * len(header))
    totals: dict[str, list[_Errors]] = {s: [] for s in SCENES}
    for scene in SCENES:
        for obj in available_objects():
            r = measure(scene, obj, kinematics)
            totals[scene].append(r)
            cells = []
            for est in ("eq8", "extent"):
                a = _stats(r.errors[f"{est} clean"])
                b = _stats(r.errors[f"{est} noisy"])
                cells.append(
                    f"{a[0]:5.1f} {a[1]:5.1f} {a[2]:6.1f} {a[3]:5.1f} "
                    f"{b[0]:5.1f} {b[1]:5.1f}"
                )
            miss, extra = (
                "/".join(
                    str(sum(counts[f"{est} {d}"] for est in ("eq8", "extent")))
                    for d in ("clean", "noisy")
                )
                for counts in (r.missed, r.extra)
            )
            print(
                f"{scene:13s} {obj:15s} | {' | '.join(cells)} | {miss:>5s} {extra:>5s}",
                flush=True,
            )
    print("-" * len(header))
    everything = [r for s in SCENES for r in totals[s]]
    print(
        f"{'':29s} {'mean':>6s} {'p95':>6s} {'x':>6s} {'z':>6s} {'miss':>5s} "
        f"{'extra':>5s} {'ms':>5s}"
    )
    for label, group in [*((s, totals[s]) for s in SCENES), ("both", everything)]:
        for run in RUNS:
            e = np.vstack([r.errors[run] for r in group])
            a = _stats(e)
            ms = np.concatenate([r.ms[run] for r in group])
            print(
                f"{label:13s} {run:15s} {a[0]:6.1f} {a[1]:6.1f} {a[2]:6.1f} "
                f"{a[3]:6.1f} {sum(r.missed[run] for r in group):5d} "
                f"{sum(r.extra[run] for r in group):5d} {ms.mean():5.1f}"
            )
    model_ms = np.concatenate([r.model_ms for r in everything])
    print(
        f"depth model per frame: {model_ms.mean():.1f} ms (p95 "
        f"{np.percentile(model_ms, 95):.1f}); pixel stride "
        f"{PerceptionParams().pixel_stride}"
    )


if __name__ == "__main__":
    main()
