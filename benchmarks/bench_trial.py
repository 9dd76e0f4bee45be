"""A whole trial against the physics of the same trial, and where the rest goes.

For each case (a task tree on a scene with an object and a seed), in one process:

* **trial**: :func:`executive.trial.run_trial` as a campaign worker runs it, on a
  warm rig (each rig runs the case once first, untimed: the rig build, the first
  renderer and the lazy imports are paid once per scene and object per worker and
  are printed apart);
* **physics only**: the same trial's physics replayed: a reset to the same seed,
  then every ``mj_step`` call of the trial again with the controls (``ctrl``) and
  the servo set points (``act``) the trial gave it, nothing else. The final state
  is compared with the trial's (it must be the same trajectory).

The ratio trial / physics only is issue #17's measure (aim: at most 2). The
breakdown of the trial's wall time by component is exclusive time (a component's
time excludes the components it calls), measured by wrapping the component's
entry points in this process only:

    physics        mujoco.mj_step / mj_forward (also inside the reset's settling)
    whole-body     WholeBodyServer.update and send_goal (control, reach check)
    drivers        the robot's drivers (HSRDrivers.update) and its commands
    referee        Referee.update (ground-truth contact maxima)
    rendering      RenderPool (the head camera's colour and depth passes)
    depth model    the sensor model applied to the rendered depth
    perception     Perception.segment / detect
    tree & skills  the rest of the runner: ticking the tree, the skills, the
                   observers and the record

    python -m benchmarks trial
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

# world before mujoco: it picks MuJoCo's headless GL backend (MUJOCO_GL).
import world  # noqa: F401
from common import REPO_ROOT

#: (task, scene, object, seed): the baseline's grasp at each table, a round and a
#: low object, and the adaptive tree (planning and recovery).
CASES: tuple[tuple[str, str, str, int], ...] = (
    ("configs/tasks/grasp.yaml", "dining_table", "noodle_box", 101),
    ("configs/tasks/grasp.yaml", "coffee_table", "mug", 102),
    ("configs/tasks/grasp.yaml", "dining_table", "pringles_can", 103),
    ("configs/tasks/grasp.yaml", "coffee_table", "sponge", 104),
    ("configs/tasks/grasp_adaptive.yaml", "dining_table", "cup", 105),
)
REPEATS = 3


class _Clock:
    """Exclusive wall time per component, through wrapped entry points."""

    def __init__(self) -> None:
        self.totals: dict[str, float] = {}
        self._stack: list[list[float]] = []  # [start, time in nested components]

    def wrap(self, component: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(fn)
        def timed(*args: Any, **kwargs: Any) -> Any:
            frame = [time.perf_counter(), 0.0]
            self._stack.append(frame)
            try:
                return fn(*args, **kwargs)
            finally:
                self._stack.pop()
                spent = time.perf_counter() - frame[0]
                self.totals[component] = (
                    self.totals.get(component, 0.0) + spent - frame[1]
                )
                if self._stack:
                    self._stack[-1][1] += spent

        return timed

    def reset(self) -> None:
        self.totals = {}


@dataclass
class _Steps:
    """The physics calls of one trial: (ctrl, act, nstep) per mj_step call."""

    calls: list[tuple[np.ndarray, np.ndarray, int]]
    recording: bool = False


def _instrument(clock: _Clock, steps: _Steps) -> list[tuple[Any, str, Any]]:
    """Wrap the components' entry points; returns what to restore afterwards."""
    import mujoco

    from world.perception.perception import Perception
    from world.referee import Referee
    from world.render import RenderPool
    from world.robot import hsr as hsr_module
    from world.robot.drivers import HSRDrivers
    from world.wholebody.server import WholeBodyServer

    mj_step = mujoco.mj_step

    def step(model: Any, data: Any, nstep: int = 1) -> None:
        if steps.recording:
            steps.calls.append((data.ctrl.copy(), data.act.copy(), nstep))
        mj_step(model, data, nstep)

    undo: list[tuple[Any, str, Any]] = [
        (mujoco, "mj_step", mj_step),
        (mujoco, "mj_forward", mujoco.mj_forward),
        (hsr_module, "apply_depth_model", hsr_module.apply_depth_model),
    ]
    mujoco.mj_step = clock.wrap("physics", step)
    mujoco.mj_forward = clock.wrap("physics", mujoco.mj_forward)
    patches: tuple[tuple[type, str, str], ...] = (
        (WholeBodyServer, "update", "whole-body"),
        (WholeBodyServer, "send_goal", "whole-body"),
        (HSRDrivers, "update", "drivers"),
        (Referee, "update", "referee"),
        (RenderPool, "render_rgbd", "rendering"),
        (RenderPool, "render", "rendering"),
        (Perception, "segment", "perception"),
        (Perception, "detect", "perception"),
    )
    for cls, name, component in patches:
        undo.append((cls, name, getattr(cls, name)))
        setattr(cls, name, clock.wrap(component, getattr(cls, name)))
    hsr_module.apply_depth_model = clock.wrap(  # type: ignore[attr-defined]
        "depth model", hsr_module.apply_depth_model
    )
    return undo


def _replay(
    rig: Any, seed: int, calls: list[tuple[np.ndarray, np.ndarray, int]]
) -> float:
    """Reset to the trial's seed and run its physics calls again [s of wall time]."""
    import mujoco

    from executive.trial.seeds import TrialStreams

    sim = rig.sim
    model, data = sim.model, sim.data
    start = time.perf_counter()
    sim.reset(TrialStreams.from_seed(seed).placement)
    for ctrl, act, nstep in calls:
        data.ctrl[:] = ctrl
        data.act[:] = act
        mujoco.mj_step(model, data, nstep)
    return time.perf_counter() - start


COMPONENTS = (
    "physics",
    "whole-body",
    "drivers",
    "referee",
    "rendering",
    "depth model",
    "perception",
    "tree & skills",
)


def main() -> None:
    """Print each case's trial and physics-only wall time and the breakdown."""
    clock = _Clock()
    steps = _Steps(calls=[])
    undo = _instrument(clock, steps)
    try:
        _measure(clock, steps)
    finally:  # the other benchmarks of this process run unwrapped
        for owner, name, original in undo:
            setattr(owner, name, original)


def _measure(clock: _Clock, steps: _Steps) -> None:
    from executive.trial.request import TrialRequest
    from executive.trial.rig import cached_rig
    from executive.trial.run import load_trial_tree, run_trial

    print(
        f"{'case':<44} {'sim [s]':>8} {'trial [s]':>10} {'physics [s]':>12} "
        f"{'ratio':>6}  same end state"
    )
    sums = {"trial": 0.0, "physics": 0.0, "sim": 0.0}
    breakdown: dict[str, float] = {}
    for task, scene, obj, seed in CASES:
        request = TrialRequest(
            task=REPO_ROOT / task, scene=scene, object=obj, seed=seed
        )
        tree = load_trial_tree(request)
        start = time.perf_counter()
        rig = cached_rig(scene, obj)
        run_trial(request, tree=tree, rig=rig)  # warm: first renderer, imports
        cold = time.perf_counter() - start
        best_trial, best_physics, totals = float("inf"), float("inf"), {}
        for _ in range(REPEATS):
            clock.reset()
            steps.calls = []  # the trial's physics calls after its reset
            start = time.perf_counter()
            record = _run_recorded(request, tree, rig, steps)
            wall = time.perf_counter() - start
            end_state = rig.sim.data.qpos.copy()
            if wall < best_trial:
                best_trial, totals = wall, dict(clock.totals)
            physics = _replay(rig, seed, list(steps.calls))
            same = bool(np.array_equal(end_state, rig.sim.data.qpos))
            best_physics = min(best_physics, physics)
        totals["tree & skills"] = best_trial - sum(totals.values())
        for k, v in totals.items():
            breakdown[k] = breakdown.get(k, 0.0) + v
        sums["trial"] += best_trial
        sums["physics"] += best_physics
        sums["sim"] += record.sim_time_s
        name = f"{task.removeprefix('configs/tasks/')} {scene}/{obj}/{seed}"
        print(
            f"{name:<44} {record.sim_time_s:>8.1f} {best_trial:>10.3f} "
            f"{best_physics:>12.3f} {best_trial / best_physics:>6.2f}  {same}"
            f"   (first run with the rig build: {cold:.2f} s)"
        )
    print(
        f"{'all':<44} {sums['sim']:>8.1f} {sums['trial']:>10.3f} "
        f"{sums['physics']:>12.3f} {sums['trial'] / sums['physics']:>6.2f}"
    )
    print(
        f"real-time factor: trial {sums['sim'] / sums['trial']:.0f}x, physics only "
        f"{sums['sim'] / sums['physics']:.0f}x"
    )
    print("\nwhere a trial's wall time goes (all cases, best repeat each)")
    total = sum(breakdown.values())
    periods = sums["sim"] / 0.01
    print(f"{'component':<16} {'[s]':>8} {'share':>7} {'per 10 ms period [us]':>22}")
    for name in COMPONENTS:
        value = breakdown.get(name, 0.0)
        print(
            f"{name:<16} {value:>8.3f} {value / total:>7.1%} "
            f"{value / periods * 1e6:>22.1f}"
        )
    print(f"{'total':<16} {total:>8.3f}")


def _run_recorded(request: Any, tree: Any, rig: Any, steps: _Steps) -> Any:
    """Run the trial, recording its physics calls after its reset."""
    from executive.trial.run import run_trial

    sim = rig.sim
    reset = sim.reset

    def recorded_reset(*args: Any, **kwargs: Any) -> Any:
        info = reset(*args, **kwargs)
        steps.recording = True
        return info

    sim.reset = recorded_reset  # type: ignore[method-assign]
    try:
        return run_trial(request, tree=tree, rig=rig)
    finally:
        del sim.reset
        steps.recording = False


if __name__ == "__main__":
    main()
