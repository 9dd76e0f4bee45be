"""Running a campaign's trials: a local process pool or Ray, resumable.

:func:`run_campaign` runs the trials not yet in ``DIR/trials.jsonl`` and appends
each result the moment it arrives, so an interrupted campaign loses nothing and a
second run resumes where the first stopped. A trial that raises becomes a
:class:`executive.trial.TrialError` record; a worker that dies is isolated (see
:func:`_run_pool`).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import queue
import sys
import time
import traceback
from collections.abc import Callable, Iterable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from tqdm import tqdm

from common import InputError
from executive.campaign.lock import CampaignLock
from executive.campaign.results import RESULTS_FILE, ResultStore, TrialResult
from executive.campaign.threads import (
    available_cores,
    thread_settings,
    worker_environment,
)
from executive.trial.record import TrialError
from executive.trial.request import TrialRequest

__all__ = ("Backend", "CampaignSummary", "TrialFn", "run_campaign")

Backend = Literal["process", "ray"]

#: A trial function: runs one trial and returns its record.
TrialFn = Callable[[TrialRequest], TrialResult]

#: A trial whose worker process died this many times is recorded as an error.
_MAX_CRASHES = 2


@dataclass(frozen=True, slots=True, kw_only=True)
class CampaignSummary:
    """What one call of :func:`run_campaign` did.

    Attributes:
        total: trials in the campaign.
        skipped: trials already finished before this call.
        ran: trials run by this call.
        errors: trials of this call that ended with an error.
        wall_time_s: wall time of this call [s].
        results_path: the ``trials.jsonl`` file.
        damaged_lines: lines of the results file that were not records (moved
            to ``trials.damaged.jsonl``; their trials ran again).
    """

    total: int
    skipped: int
    ran: int
    errors: int
    wall_time_s: float
    results_path: Path
    damaged_lines: tuple[int, ...] = ()


def _error(
    trial: TrialRequest,
    error_type: str,
    message: str,
    *,
    trace: str = "",
    wall_time_s: float = 0.0,
) -> TrialError:
    return TrialError(
        trial_id=trial.trial_id,
        index=trial.index,
        scene=trial.scene,
        object=trial.object,
        seed=trial.seed,
        error_type=error_type,
        message=message,
        traceback=trace,
        wall_time_s=wall_time_s,
    )


def _safe_run(trial_fn: TrialFn, trial: TrialRequest) -> TrialResult:
    """Run one trial; any exception becomes an error record, never a crash."""
    start = time.perf_counter()
    try:
        return trial_fn(trial)
    except BaseException as exc:  # a crashed trial must not stop the others
        if isinstance(exc, KeyboardInterrupt):
            raise
        return _error(
            trial,
            type(exc).__name__,
            str(exc),
            trace=traceback.format_exc(limit=20),
            wall_time_s=time.perf_counter() - start,
        )


def run_campaign(
    trials: Iterable[TrialRequest],
    out_dir: str | Path,
    *,
    trial_fn: TrialFn,
    workers: int = 1,
    backend: Backend = "process",
    address: str | None = None,
    progress: bool = True,
    manifest: AbstractContextManager[object] | None = None,
) -> CampaignSummary:
    """Run the campaign's unfinished trials and append their results.

    Args:
        trials: all trials of the campaign (from :func:`plan_trials`).
        out_dir: output directory; ``trials.jsonl`` is created or resumed there.
        trial_fn: runs one trial and returns its record (a picklable module-level
            function, or a ``functools.partial`` of one, for the process and Ray
            backends).
        workers: parallel workers (processes; for Ray, the local CPUs to start
            with when no ``address`` is given).
        backend: ``"process"`` (a local process pool) or ``"ray"``.
        address: a Ray cluster address (``ray://...`` or ``auto``); ``None``
            starts a local Ray instance.
        progress: show a progress bar on stderr.
        manifest: entered while the directory is locked, around the trials: the
            run's provenance (:class:`executive.campaign.provenance.record_run`).

    Returns:
        What this call did.

    Raises:
        InputError: bad worker count, Ray requested but not installed, or another
            campaign running into ``out_dir`` (:class:`CampaignLock`).
    """
    if workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    all_trials = list(trials)
    ids = [t.trial_id for t in all_trials]
    if len(set(ids)) != len(ids):
        raise InputError("the campaign has duplicate trial ids")
    with CampaignLock(out_dir), manifest or contextlib.nullcontext():
        return _run_locked(
            all_trials,
            out_dir,
            trial_fn=trial_fn,
            workers=workers,
            backend=backend,
            address=address,
            progress=progress,
        )


def _run_locked(
    all_trials: list[TrialRequest],
    out_dir: str | Path,
    *,
    trial_fn: TrialFn,
    workers: int,
    backend: Backend,
    address: str | None,
    progress: bool,
) -> CampaignSummary:
    store = ResultStore(Path(out_dir) / RESULTS_FILE)
    pending = [t for t in all_trials if t.trial_id not in store.finished]
    skipped = len(all_trials) - len(pending)
    start = time.perf_counter()
    bar = tqdm(
        total=len(all_trials),
        initial=skipped,
        desc="trials",
        unit="trial",
        disable=not progress,
        file=sys.stderr,
        dynamic_ncols=True,
    )
    errors = 0

    def record(result: TrialResult) -> None:
        nonlocal errors
        store.append(result)
        errors += isinstance(result, TrialError)
        status = result.status
        bar.set_postfix_str(f"{result.trial_id}: {status}")
        bar.update(1)

    try:
        if not pending:
            pass
        elif backend == "ray":
            _run_ray(pending, trial_fn, workers, address, record)
        elif workers == 1:
            for trial in pending:
                record(_safe_run(trial_fn, trial))
        else:
            _run_pool(pending, trial_fn, workers, record)
    finally:
        bar.close()
        store.close()
    return CampaignSummary(
        total=len(all_trials),
        skipped=skipped,
        ran=len(pending),
        errors=errors,
        wall_time_s=time.perf_counter() - start,
        results_path=store.path,
        damaged_lines=store.damaged,
    )


def _cells(trials: list[TrialRequest]) -> list[list[TrialRequest]]:
    """The trials grouped by rig (scene, object, library), in campaign order."""
    cells: dict[tuple[str, str, Path | None], list[TrialRequest]] = {}
    for trial in trials:
        cells.setdefault((trial.scene, trial.object, trial.library), []).append(trial)
    return list(cells.values())


def _batches(cells: list[list[TrialRequest]], workers: int) -> list[list[TrialRequest]]:
    """What the workers take: whole cells, then the last cells trial by trial.

    Whole cells build each rig once; the last ``workers`` cells are shared one
    trial at a time so that no worker idles while another finishes a cell.
    """
    whole = max(0, len(cells) - workers)
    return [*cells[:whole], *([t] for cell in cells[whole:] for t in cell)]


#: The worker's end of the results queue (set by :func:`_init_worker`).
_results: Any = None


def _init_worker(results: Any) -> None:
    global _results  # noqa: PLW0603 - a process pool worker's one shared handle
    _results = results


def _run_cell(trial_fn: TrialFn, trials: list[TrialRequest]) -> int:
    """In a worker: one rig's trials in order, each result sent as it finishes."""
    for trial in trials:
        _results.put(_safe_run(trial_fn, trial))
    return len(trials)


def _run_pool(
    pending: list[TrialRequest],
    trial_fn: TrialFn,
    workers: int,
    record: Callable[[TrialResult], None],
) -> None:
    """Local process pool; a dead worker breaks the pool, which is rebuilt.

    A worker takes a whole cell (the trials of one scene and object) at a time, so
    each rig is built by one worker only (building one costs about as much as a
    trial); the last cells are shared trial by trial (:func:`_batches`). A worker
    sends each trial's result the moment it finishes, so nothing done is lost.
    When a worker dies every batch still in the pool fails with it, so none can be
    blamed yet: the trials without a result are run again one at a time,
    each alone in the pool, where a death can only be the running trial's. A trial
    that kills its worker :data:`_MAX_CRASHES` times alone is recorded as an error.
    """
    # spawn, not fork: MuJoCo's GL contexts and threads do not survive a fork.
    context = multiprocessing.get_context("spawn")
    # Each worker's libraries get their share of the cores, not all of them
    # (executive.campaign.threads).
    threads = thread_settings(workers, cores=available_cores())
    # A manager's queue, not a pipe: a put returns once the result is with the
    # manager, so a worker that dies cannot leave half a message behind.
    with worker_environment(threads), context.Manager() as manager:
        _run_cells(
            pending, trial_fn, workers, record, context=context, results=manager.Queue()
        )


def _run_cells(
    pending: list[TrialRequest],
    trial_fn: TrialFn,
    workers: int,
    record: Callable[[TrialResult], None],
    *,
    context: Any,
    results: Any,
) -> None:
    """:func:`_run_pool`'s work, with the spawn context and the results queue."""
    recorded: set[str] = set()

    def take(timeout_s: float) -> bool:
        try:
            result = results.get(timeout=timeout_s)
        except queue.Empty:
            return False
        recorded.add(result.trial_id)
        record(result)
        return True

    with cf.ProcessPoolExecutor(
        max_workers=workers,
        mp_context=context,
        initializer=_init_worker,
        initargs=(results,),
    ) as pool:
        futures = {
            pool.submit(_run_cell, trial_fn, batch): batch
            for batch in _batches(_cells(pending), workers)
        }
        running = set(futures)
        broken: list[list[TrialRequest]] = []
        while running:
            take(0.05)
            done, running = cf.wait(running, timeout=0)
            for future in done:
                try:
                    future.result()
                except cf.process.BrokenProcessPool:
                    broken.append(futures[future])
        finished = {t.trial_id for f in futures for t in futures[f]} - {
            t.trial_id for cell in broken for t in cell
        }
        while not finished <= recorded:
            take(1.0)
    # What the broken workers sent before they died: a put returns once the
    # manager holds the result, and every worker has exited, so all of it is
    # queued already (no waiting for more).
    while take(0.0):
        pass
    suspects = [t for cell in broken for t in cell if t.trial_id not in recorded]
    crashes: dict[str, int] = {}
    while suspects:
        trial = suspects[0]
        with cf.ProcessPoolExecutor(max_workers=1, mp_context=context) as single:
            while suspects and suspects[0] is trial:
                try:
                    result = single.submit(_safe_run, trial_fn, trial).result()
                except cf.process.BrokenProcessPool:
                    crashes[trial.trial_id] = crashes.get(trial.trial_id, 0) + 1
                    if crashes[trial.trial_id] >= _MAX_CRASHES:
                        record(
                            _error(
                                trial,
                                "WorkerCrashed",
                                f"the worker process died {_MAX_CRASHES} times "
                                "while running this trial alone",
                            )
                        )
                        suspects.pop(0)
                    break  # the pool is broken: start a new one
                record(result)
                suspects.pop(0)
                if suspects:
                    trial = suspects[0]


def _run_ray(
    pending: list[TrialRequest],
    trial_fn: TrialFn,
    workers: int,
    address: str | None,
    record: Callable[[TrialResult], None],
) -> None:
    """Ray tasks, one CPU each, scheduled by Ray."""
    try:
        import ray
    except ImportError as exc:
        raise InputError(
            "the ray backend needs Ray",
            fix='Install it with: .venv/bin/pip install -e ".[ray]"',
        ) from exc
    started_here = not ray.is_initialized()
    if started_here:
        if address is None:
            ray.init(
                num_cpus=workers,
                include_dashboard=False,
                log_to_driver=False,
                configure_logging=False,
            )
        else:
            ray.init(address=address, log_to_driver=False, configure_logging=False)
    try:
        # One CPU per task, so one thread per library in each (as Ray does for
        # OpenMP alone; executive.campaign.threads).
        remote = ray.remote(
            num_cpus=1,
            max_retries=_MAX_CRASHES - 1,
            runtime_env={"env_vars": thread_settings(1, cores=1)},
        )(_safe_run)
        refs = {remote.remote(trial_fn, t): t for t in pending}
        waiting = list(refs)
        while waiting:
            done, waiting = ray.wait(waiting, num_returns=1)
            for ref in done:
                trial = refs[ref]
                try:
                    record(ray.get(ref))
                except ray.exceptions.RayError as exc:
                    record(
                        _error(trial, "WorkerCrashed", f"{type(exc).__name__}: {exc}")
                    )
    finally:
        if started_here:
            ray.shutdown()
