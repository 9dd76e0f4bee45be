"""Plot the paper's concave-versus-convex problem of eq. 6 and its fix.

The dining-table primitive (learned from the synthetic dining demonstration) is
executed from a coffee-table pregrasp whose hand starts below the grasp point, so
g - y0 changes sign in z, and from one level with it (g = y0 in z). Run from the
checkout root::

    .venv/bin/python docs/primitives/plot_concave_convex.py

It writes ``docs/primitives/concave_convex.png``. The same numbers are checked in
``tests/primitives/test_formulations.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "primitives" / "concave_convex.png"
COFFEE_TOP_M = 0.42
COFFEE_GOAL = np.array([0.58, 0.05, 0.47])
CASES = (
    ("start 4 cm below the goal: g - y0 changes sign", np.array([0.28, 0.03, 0.43])),
    ("start level with the goal: g = y0", np.array([0.28, 0.03, 0.47])),
)


def main() -> int:
    """Draw the figure; return the exit code."""
    sys.path.insert(0, str(ROOT))
    from primitives import DMP, load_demonstration

    demo = load_demonstration(
        ROOT / "configs" / "demos" / "synthetic" / "grasp_dining.csv",
        dims=("x", "y", "z"),
    )
    learned = {
        f: DMP.learn(demo.t, demo.y, formulation=f, dims=demo.dims)
        for f in ("ijspeert", "hoffmann")
    }
    figure, axes = plt.subplots(1, 3, figsize=(13.0, 3.8))
    axis = axes[0]
    axis.plot(demo.y[:, 0], demo.y[:, 2], ".", ms=3, color="0.6", label="demonstration")
    reproduced = learned["hoffmann"].rollout().y
    axis.plot(reproduced[:, 0], reproduced[:, 2], color="C0", label="reproduction")
    axis.plot(
        [reproduced[0, 0], reproduced[-1, 0]],
        [reproduced[0, 2], reproduced[-1, 2]],
        "k:",
        lw=0.8,
        label="straight line",
    )
    axis.set_title("dining table (synthetic demo): concave", fontsize="medium")
    for axis, (title, start) in zip(axes[1:], CASES, strict=True):
        for formulation, colour, label in (
            ("ijspeert", "C3", "ijspeert (eq. 6)"),
            ("hoffmann", "C2", "hoffmann"),
        ):
            y = learned[formulation].rollout(start, COFFEE_GOAL).y
            axis.plot(y[:, 0], y[:, 2], color=colour, label=label)
        axis.plot([start[0], COFFEE_GOAL[0]], [start[2], COFFEE_GOAL[2]], "k:", lw=0.8)
        axis.axhline(COFFEE_TOP_M, color="saddlebrown", lw=2, label="coffee table top")
        axis.set_title(f"coffee table, {title}", fontsize="medium")
    for axis in axes:
        axis.set_xlabel("x forward [m]")
        axis.set_ylabel("z up [m]")
        axis.legend(fontsize="small", loc="best")
    figure.suptitle(
        "The dining-table primitive at the coffee table: eq. 6 mirrors (or flattens) "
        "the demonstrated bend; the hoffmann formulation keeps it",
        fontsize="medium",
    )
    figure.tight_layout()
    figure.savefig(OUT, dpi=110)
    print(f"wrote {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
