"""Lucy's DMP against movement_primitives (dfki-ric, PyPI movement-primitives).

Both learn the same demonstrations with 50 basis functions per dimension, in the
same process:

* ``smooth``: a clean rest-to-rest 6-D motion, 1000 samples over 5 s;
* ``dining``: the synthetic dining-table approach of ``configs/demos/synthetic``
  (30 Hz, 1 mm / 5 mrad noise), scored against its noise-free path.

Measured: learning time, rollout time (5 s at dt = 10 ms, every movement_primitives
integrator), time per online step, and the reproduction RMSE relative to each
dimension's range. Times are the best of several repeats.
"""

from __future__ import annotations

import importlib.util
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from common.paths import REPO_ROOT
from primitives import DMP, DMPStepper, load_demonstration

N_BASIS = 50
DT_S = 0.01
REPEATS = 5


def _best(fn: Callable[[], Any], loops: int) -> float:
    """Best time per call in [s] over REPEATS runs of ``loops`` calls."""
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(loops):
            fn()
        best = min(best, (time.perf_counter() - start) / loops)
    return best


def _smooth() -> tuple[np.ndarray, np.ndarray, Callable[[np.ndarray], np.ndarray]]:
    duration = 5.0
    start = np.array([0.30, 0.00, 0.80, 1.50, 0.10, -0.20])
    goal = np.array([0.60, 0.05, 0.75, 1.60, 0.00, 0.10])
    height = np.array([0.00, 0.03, 0.04, 0.10, 0.05, 0.02])

    def truth(t: np.ndarray) -> np.ndarray:
        s = np.clip(t / duration, 0.0, 1.0)
        progress = 10 * s**3 - 15 * s**4 + 6 * s**5
        bump = 16 * s**2 * (1 - s) ** 2
        return start + (goal - start) * progress[:, None] + height * bump[:, None]

    t = np.linspace(0.0, duration, 1000)
    return t, truth(t), truth


def _dining() -> tuple[np.ndarray, np.ndarray, Callable[[np.ndarray], np.ndarray]]:
    generator = REPO_ROOT / "docs" / "primitives" / "make_synthetic_demos.py"
    spec = importlib.util.spec_from_file_location("_synthetic_demos", generator)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    approach = next(a for a in module.APPROACHES if a.name == "grasp_dining")
    demo = load_demonstration(
        Path(REPO_ROOT / "configs/demos/synthetic/grasp_dining.csv")
    )
    return demo.t, demo.y, lambda t: module.path(approach, t)


def _rmse(y: np.ndarray, truth: np.ndarray, relative: bool) -> float:
    """Largest RMSE over the dimensions: relative to their range, or in units."""
    error = np.sqrt(np.mean((y - truth) ** 2, axis=0))
    return float(np.max(error / np.ptp(truth, axis=0) if relative else error))


def _compare(
    name: str,
    t: np.ndarray,
    y: np.ndarray,
    truth: Callable[[np.ndarray], np.ndarray],
    *,
    relative: bool,
) -> None:
    from movement_primitives.dmp import DMP as MPDMP
    from movement_primitives.dmp._dmp import DMP_STEP_FUNCTIONS

    duration = float(t[-1] - t[0])
    n_dims = y.shape[1]

    ours_learn = _best(lambda: DMP.learn(t, y, n_basis=N_BASIS), 3)
    ours = DMP.learn(t, y, n_basis=N_BASIS)
    ours_rollout = _best(lambda: ours.rollout(dt=DT_S), 20)
    trajectory = ours.rollout(dt=DT_S)
    ours_error = _rmse(trajectory.y, truth(trajectory.t), relative)
    stepper = DMPStepper(ours)

    def ours_steps() -> None:
        stepper.begin(ours.start, ours.goal, duration)
        for _ in range(100):
            stepper.step(DT_S)

    ours_step = _best(ours_steps, 3) / 100

    def make_mp() -> MPDMP:
        model = MPDMP(
            n_dims=n_dims, execution_time=duration, dt=DT_S, n_weights_per_dim=N_BASIS
        )
        model.imitate(t - t[0], y)
        return model

    mp_learn = _best(make_mp, 3)
    mp = make_mp()
    rows = [("lucy (exact hold)", ours_learn, ours_rollout, ours_step, ours_error)]
    for function in DMP_STEP_FUNCTIONS:
        mp.configure(start_y=mp.start_y, goal_y=mp.goal_y)
        rollout_s = _best(lambda f=function: mp.open_loop(step_function=f), 2)
        times, positions = mp.open_loop(step_function=function)
        error = _rmse(positions, truth(times), relative)

        def mp_steps(function: str = function) -> None:
            mp.reset()
            position, velocity = mp.start_y.copy(), np.zeros(n_dims)
            for _ in range(100):
                position, velocity = mp.step(position, velocity, step_function=function)

        step_s = _best(mp_steps, 2) / 100
        rows.append(
            (f"movement_primitives {function}", mp_learn, rollout_s, step_s, error)
        )

    fastest = min(rows[1:], key=lambda r: r[2])
    fastest_step = min(r[3] for r in rows[1:])
    print(f"\n{name}: {y.shape[0]} samples, {n_dims} dims, {duration:.1f} s")
    header = ("learn ms", "rollout ms", "step us", "rel. RMSE" if relative else "RMSE")
    print(f"{'':34s} " + " ".join(f"{h:>10s}" for h in header))
    for label, learn_s, rollout_s, step_s, error in rows:
        cells = (f"{learn_s * 1e3:10.2f}", f"{rollout_s * 1e3:10.3f}")
        cells += (f"{step_s * 1e6:10.1f}", f"{error:10.2e}")
        print(f"{label:34s} " + " ".join(cells))
    print(
        f"lucy vs movement_primitives' fastest ({fastest[0].split()[-1]}): "
        f"rollout {fastest[2] / ours_rollout:.0f}x faster, "
        f"RMSE {fastest[4] / ours_error:.0f}x smaller; "
        f"online step {fastest_step / ours_step:.1f}x faster than its fastest step; "
        f"learning {mp_learn / ours_learn:.2f}x"
    )


def main() -> None:
    """Run both comparisons and print their tables."""
    _compare("smooth", *_smooth(), relative=True)
    _compare(
        "dining (noisy; RMSE in m or rad vs the noise-free path)",
        *_dining(),
        relative=False,
    )


if __name__ == "__main__":
    main()
