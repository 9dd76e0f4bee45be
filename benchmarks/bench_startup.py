"""How fast the ``lucy`` command starts: whole processes, several runs, the median.

Each command runs as a fresh process (the installed ``lucy`` console script, the way
a user starts it), ``RUNS`` times; the table gives the median wall time beside the
target of issue #11 (``--version`` and ``--help`` at most 0.3 s, ``lucy tree FILE``
at most 1.5 s) and, as the floor, a bare ``python -c pass`` in the same run.

    python -m benchmarks startup
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LUCY = str(Path(sys.executable).parent / "lucy")
RUNS = 7

#: Command line, target wall time [s] (None: no target, a reference).
CASES: tuple[tuple[tuple[str, ...], float | None], ...] = (
    ((sys.executable, "-c", "pass"), None),
    ((LUCY, "--version"), 0.3),
    ((LUCY, "--help"), 0.3),
    ((LUCY, "run", "--help"), 0.3),
    ((LUCY, "tree", "configs/tasks/grasp.yaml"), 1.5),
    ((LUCY, "tree", "configs/tasks/pick_and_place.yaml"), 1.5),
)


def _median_s(cmd: tuple[str, ...]) -> float:
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, capture_output=True, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    """Print the median start-up time of each command against its target."""
    print(f"{'command':<44} {'median [s]':>11} {'target [s]':>11}  verdict")
    for cmd, target in CASES:
        median = _median_s(cmd)
        name = " ".join(Path(cmd[0]).name if i == 0 else c for i, c in enumerate(cmd))
        if target is None:
            print(f"{name:<44} {median:>11.3f} {'(floor)':>11}")
            continue
        verdict = "ok" if median <= target else "SLOWER THAN TARGET"
        print(f"{name:<44} {median:>11.3f} {target:>11.1f}  {verdict}")
    print(f"({RUNS} runs each, median; one process per run)")


if __name__ == "__main__":
    main()
