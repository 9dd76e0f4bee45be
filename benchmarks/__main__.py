"""Run every ``benchmarks/bench_*.py`` module (or the ones named) and print results.

Usage: ``python -m benchmarks [NAME ...]`` where NAME is e.g. ``dmp`` for
``bench_dmp.py``. Each module exposes ``main() -> None`` and prints its own table
with ratios against the peers it compares with.
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path


def _modules() -> list[str]:
    here = Path(__file__).parent
    return sorted(p.stem for p in here.glob("bench_*.py"))


def main(argv: list[str]) -> int:
    available = _modules()
    wanted = [f"bench_{n}" if not n.startswith("bench_") else n for n in argv]
    unknown = sorted(set(wanted) - set(available))
    if unknown:
        print(
            f"unknown benchmark(s) {', '.join(unknown)}; valid choices: "
            f"{', '.join(m.removeprefix('bench_') for m in available)}",
            file=sys.stderr,
        )
        return 2
    for name in wanted or available:
        print(f"\n=== {name} ===", flush=True)
        start = time.perf_counter()
        importlib.import_module(f"benchmarks.{name}").main()
        print(f"({name}: {time.perf_counter() - start:.1f} s)", flush=True)
    if not available:
        print("no benchmarks yet")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
