"""Campaign throughput: the baseline campaign on one worker and on two, side by side.

Runs trials of ``configs/campaigns/table1_lucy.yaml`` (the 300-trial Table 1
campaign of the baseline tree) through the campaign runner (the process pool the
``lucy campaign`` command uses, no recordings) into temporary directories, first
on one worker, then on two, and prints the wall time, the throughput and the
two-worker speed-up. One worker runs in the benchmark's own process, its libraries
with their own thread counts; two get the cores shared out among their libraries'
thread pools as every campaign does (``executive.campaign.threads``). Issue #17's
targets: the 300 trials in at most 90 s on two workers, and two workers at least
1.8x one.

By default it runs a subset that keeps the campaign's shape (every trial of the
first ``LUCY_BENCH_CELLS`` cells, 6 unless set: ten seeds per cell, so each worker
builds a rig per cell as in the full campaign) and projects the 300-trial time from
the two-worker throughput; ``LUCY_BENCH_CAMPAIGN=full`` runs all 300 trials (about
six minutes for both runs). As the machine's own peer it also times a CPU-bound
pure-Python loop in one process and in two at once: the speed-up two cores give at
all; and warm trials (rigs built, first trials run) in one process alone and in
two at once, interleaved the same way, the speed-up of the trials themselves
without the campaign's start-up, rig builds and last trials, and less at the mercy
of the machine's drift between the one-worker and the two-worker runs.

    python -m benchmarks campaign
    LUCY_BENCH_CAMPAIGN=full python -m benchmarks campaign
"""

from __future__ import annotations

import functools
import multiprocessing
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from common import REPO_ROOT
from executive.campaign import load_campaign, plan_trials, run_campaign
from executive.campaign.threads import (
    available_cores,
    thread_settings,
    worker_environment,
)
from executive.campaign.worker import run_campaign_trial
from executive.trial.request import TrialRequest

CAMPAIGN = REPO_ROOT / "configs" / "campaigns" / "table1_lucy.yaml"


def _trials() -> tuple[tuple[TrialRequest, ...], int]:
    spec = load_campaign(CAMPAIGN)
    trials = plan_trials(spec, CAMPAIGN)
    if os.environ.get("LUCY_BENCH_CAMPAIGN") == "full":
        return trials, len(trials)
    cells = int(os.environ.get("LUCY_BENCH_CELLS", "6"))
    # Spread the cells over both scenes: objects in turn, each on both tables.
    per_cell = len(spec.seeds)
    by_cell: dict[tuple[str, str], list[TrialRequest]] = {}
    for trial in trials:
        by_cell.setdefault((trial.scene, trial.object), []).append(trial)
    chosen = [
        (scene, obj)
        for obj in spec.objects[: (cells + 1) // 2]
        for scene in spec.scenes
    ][:cells]
    subset = tuple(t for cell in chosen for t in by_cell[cell])
    assert len(subset) == cells * per_cell
    return subset, len(trials)


def _run(trials: tuple[TrialRequest, ...], workers: int) -> float:
    with tempfile.TemporaryDirectory(prefix="lucy-bench-campaign-") as out:
        summary = run_campaign(
            trials,
            Path(out),
            trial_fn=functools.partial(run_campaign_trial, keep_rrd="none"),
            workers=workers,
            progress=False,
        )
        if summary.errors:
            raise RuntimeError(f"{summary.errors} trials raised; see {out}")
        return summary.wall_time_s


def _spin(_: int) -> float:
    """A CPU-bound pure-Python loop [s of wall time]: the machine's own peer."""
    start = time.perf_counter()
    total = 0
    for i in range(10_000_000):
        total += i
    return time.perf_counter() - start


def _alone_and_together(
    pool: Any, fn: Callable[[Any], float], arg: Any
) -> tuple[list[float], list[list[float]]]:
    """``fn(arg)`` in one of the pool's two processes, then in both at once.

    Alone and together alternate five times (the machine's speed drifts).

    Returns:
        (the five results alone, the five pairs of results together).
    """
    pool.map(_spin, [0, 1], chunksize=1)  # both processes started and warm
    alone, together = [], []
    for _ in range(5):
        alone.append(pool.apply(fn, (arg,)))
        together.append(pool.map(fn, [arg, arg], chunksize=1))
    return alone, together


def _machine_scaling() -> float:
    """Throughput of two loops at once over one alone, in the same two processes.

    The medians of :func:`_alone_and_together` are compared.
    """
    context = multiprocessing.get_context("spawn")
    with context.Pool(2) as pool:
        alone, together = _alone_and_together(pool, _spin, 0)
    return 2.0 * statistics.median(alone) / statistics.median(max(t) for t in together)


#: Warm trials of the scaling measure: two cells of the campaign, in turn.
_WARM_CASES = (
    ("configs/tasks/grasp.yaml", "dining_table", "noodle_box", 101),
    ("configs/tasks/grasp.yaml", "coffee_table", "mug", 102),
)
#: Seconds of each alone or together spell of the scaling measure.
_SPELL_S = 5.0

_warm: list[tuple[Any, Any, Any]] = []


def _warm_up() -> None:
    """A pool process's initializer: build the rigs and run each case once."""
    from executive.trial.request import TrialRequest
    from executive.trial.rig import cached_rig
    from executive.trial.run import load_trial_tree, run_trial

    for task, scene, obj, seed in _WARM_CASES:
        request = TrialRequest(
            task=REPO_ROOT / task, scene=scene, object=obj, seed=seed
        )
        tree, rig = load_trial_tree(request), cached_rig(scene, obj)
        run_trial(request, tree=tree, rig=rig)
        _warm.append((request, tree, rig))


def _warm_trials(seconds: float) -> float:
    """Warm trials in turn for about ``seconds`` [trials per second]."""
    from executive.trial.run import run_trial

    start = time.perf_counter()
    done = 0
    while time.perf_counter() - start < seconds:
        request, tree, rig = _warm[done % len(_warm)]
        run_trial(request, tree=tree, rig=rig)
        done += 1
    return done / (time.perf_counter() - start)


def _trial_scaling() -> tuple[float, float]:
    """Warm trials in one process alone, then in two at once, interleaved.

    The two processes start as a two-worker campaign's do (the cores shared out
    among their libraries' thread pools) and build their rigs first, so only
    trials are timed; the medians of :func:`_alone_and_together` are compared,
    like :func:`_machine_scaling`.

    Returns:
        (trials per second alone, two at once over alone).
    """
    context = multiprocessing.get_context("spawn")
    with (
        worker_environment(thread_settings(2, cores=available_cores())),
        context.Pool(2, initializer=_warm_up) as pool,
    ):
        alone, together = _alone_and_together(pool, _warm_trials, _SPELL_S)
    rate = statistics.median(alone)
    return rate, statistics.median(sum(t) for t in together) / rate


def main() -> None:
    """Print one-worker and two-worker wall time and throughput."""
    trials, total = _trials()
    print(
        f"{len(trials)} trials of {CAMPAIGN.relative_to(REPO_ROOT)} "
        f"({'all' if len(trials) == total else f'a subset of {total}'}), "
        "process pool, no recordings"
    )
    shares = thread_settings(2, cores=available_cores())
    print(
        "one worker runs in this process with the libraries' own thread counts; "
        "each of two gets "
        + (", ".join(f"{k}={v}" for k, v in shares.items()) or "the threads you set")
    )
    print(f"{'workers':>8} {'wall [s]':>9} {'trials/s':>9} {f'{total} trials [s]':>16}")
    rates = {}
    for workers in (1, 2):
        wall = _run(trials, workers)
        rates[workers] = len(trials) / wall
        projected = total / rates[workers]
        print(f"{workers:>8} {wall:>9.1f} {rates[workers]:>9.2f} {projected:>16.1f}")
    print(
        f"the machine itself (a pure-Python loop in one process, then in two at "
        f"once): {_machine_scaling():.2f}x"
    )
    rate, scaling = _trial_scaling()
    print(
        f"warm trials, one process alone ({rate:.2f} trials/s) and two at once as two "
        f"workers start, interleaved: {scaling:.2f}x"
    )
    print(
        f"two workers / one: {rates[2] / rates[1]:.2f}x (target >= 1.8x); "
        f"{total} trials on two workers: {total / rates[2]:.1f} s (target <= 90 s)"
        + ("" if len(trials) == total else ", projected from the subset")
    )


if __name__ == "__main__":
    main()
