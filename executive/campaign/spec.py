"""Campaigns: many trials of one task over scenes, objects and seeds.

A campaign file (``configs/campaigns/*.yaml``) names a task tree, the scenes, the
objects and the seeds. :func:`plan_trials` expands it into :class:`TrialSpec` values;
:func:`run_campaign` runs the ones not yet finished on a local process pool or on
Ray, appending each result to ``DIR/trials.jsonl`` the moment it arrives, so an
interrupted campaign loses nothing and a second run resumes where the first
stopped.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import multiprocessing
import os
import sys
import time
import traceback
from collections.abc import Callable, Iterable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field
from tqdm import tqdm

from common import SPEC_CONFIG, ConfigError, InputError, load_yaml, parse_spec

__all__ = (
    "Backend",
    "CampaignSpec",
    "CampaignSummary",
    "RrdPolicy",
    "TrialFn",
    "TrialSpec",
    "load_campaign",
    "plan_trials",
    "read_results",
    "run_campaign",
)

Backend = Literal["process", "ray"]
RrdPolicy = Literal["none", "failed", "all"]

#: A trial function: runs one trial and returns its JSON-able result.
TrialFn = Callable[["TrialSpec"], dict[str, Any]]

#: Name of the results file inside the campaign's output directory.
RESULTS_FILE = "trials.jsonl"

#: A trial whose worker process died this many times is recorded as an error.
_MAX_CRASHES = 2


@dataclass(frozen=True, slots=True, kw_only=True)
class CampaignSpec:
    """A campaign file, validated.

    Attributes:
        name: campaign name, used in the report.
        task: the task tree file, relative to the campaign file's directory or to
            ``configs/`` (first match wins), or absolute.
        args: values for the tree's arguments, the same for every trial.
        scenes: scene names (``configs/scenes/<name>.yaml``).
        objects: object ids (``configs/objects/<id>.yaml``).
        seeds: the per-trial seeds, used for every (scene, object) cell, so each
            object sees the same placements; their number is the trials per cell.
        max_sim_time_s: sim-time budget of one trial [s].
        reference: published successes per object and scene (the paper's Table 1),
            shown beside ours in the report.
        reference_trials: trials per cell behind ``reference``.
        reference_label: how the report names the reference column.
    """

    __pydantic_config__ = SPEC_CONFIG

    name: str
    task: str
    args: dict[str, str | int | float | bool] = field(default_factory=dict)
    scenes: Annotated[tuple[str, ...], Field(min_length=1)]
    objects: Annotated[tuple[str, ...], Field(min_length=1)]
    seeds: Annotated[tuple[int, ...], Field(min_length=1)]
    max_sim_time_s: Annotated[float, Field(gt=0.0)] = 120.0
    reference: dict[str, dict[str, int]] = field(default_factory=dict)
    reference_trials: Annotated[int, Field(ge=1)] = 10
    reference_label: str = "paper"


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialSpec:
    """One trial of a campaign: everything a worker needs to run it.

    Attributes:
        trial_id: ``scene/object/index``, unique within the campaign.
        task: absolute path of the task tree file.
        scene: scene name.
        object: object id.
        index: trial number within its cell, from 0.
        seed: the trial's seed.
        max_sim_time_s: sim-time budget [s].
        args: the tree's arguments.
        rrd: where to write the trial's Rerun recording, or ``None``.
        rrd_policy: keep the recording for every trial or only failed ones.
    """

    trial_id: str
    task: str
    scene: str
    object: str
    index: int
    seed: int
    max_sim_time_s: float
    args: tuple[tuple[str, str | int | float | bool], ...] = ()
    rrd: str | None = None
    rrd_policy: RrdPolicy = "none"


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
    """

    total: int
    skipped: int
    ran: int
    errors: int
    wall_time_s: float
    results_path: Path


def load_campaign(path: str | Path) -> CampaignSpec:
    """Read and validate a campaign file.

    Args:
        path: the YAML file.

    Returns:
        The campaign spec.

    Raises:
        ConfigError: the file is missing or does not match the schema.
    """
    data = load_yaml(path, what="campaign file")
    return parse_spec(CampaignSpec, data, source=path, what="campaign")


def resolve_task(spec: CampaignSpec, campaign_path: str | Path) -> Path:
    """Find the campaign's task file.

    Args:
        spec: the campaign.
        campaign_path: the campaign file, for relative task paths.

    Returns:
        The absolute path of the task tree file.

    Raises:
        ConfigError: no such file.
    """
    from common.paths import configs_dir

    task = Path(spec.task)
    candidates = (
        [task]
        if task.is_absolute()
        else [
            Path(campaign_path).parent / task,
            configs_dir() / task,
            Path.cwd() / task,
        ]
    )
    for candidate in candidates:
        if candidate.is_file():
            return candidate.resolve()
    raise ConfigError(
        f"task file {spec.task!r} not found",
        source=campaign_path,
        fix="Give a path relative to the campaign file or to configs/, "
        f"tried: {', '.join(str(c) for c in candidates)}",
    )


def plan_trials(
    spec: CampaignSpec,
    campaign_path: str | Path,
    *,
    out_dir: str | Path | None = None,
    rrd_policy: RrdPolicy = "none",
) -> tuple[TrialSpec, ...]:
    """Expand a campaign into its trials, in a fixed order.

    Args:
        spec: the campaign.
        campaign_path: the campaign file (resolves the task path).
        out_dir: the campaign's output directory (for per-trial .rrd paths).
        rrd_policy: which trials keep a Rerun recording.

    Returns:
        The trials, scene-major, then object, then seed index.
    """
    task = str(resolve_task(spec, campaign_path))
    trials: list[TrialSpec] = []
    for scene in spec.scenes:
        for obj in spec.objects:
            for index, seed in enumerate(spec.seeds):
                trial_id = f"{scene}/{obj}/{index:02d}"
                rrd = None
                if rrd_policy != "none" and out_dir is not None:
                    rrd = str(
                        Path(out_dir) / "rrd" / f"{scene}__{obj}__{index:02d}.rrd"
                    )
                trials.append(
                    TrialSpec(
                        trial_id=trial_id,
                        task=task,
                        scene=scene,
                        object=obj,
                        index=index,
                        seed=seed,
                        max_sim_time_s=spec.max_sim_time_s,
                        args=tuple(sorted(spec.args.items())),
                        rrd=rrd,
                        rrd_policy=rrd_policy,
                    )
                )
    return tuple(trials)


def read_results(path: str | Path) -> list[dict[str, Any]]:
    """Read a ``trials.jsonl`` file, tolerating a last line cut off mid-write.

    Args:
        path: the results file (missing means no results yet).

    Returns:
        One dict per complete line, in file order; for a trial id that appears
        more than once (an error later re-run), the last line wins.
    """
    path = Path(path)
    if not path.exists():
        return []
    latest: dict[str, dict[str, Any]] = {}
    with path.open(encoding="utf-8") as stream:
        for raw in stream:
            if not raw.endswith("\n"):
                break  # cut off by an interruption; it will be re-run
            if not raw.strip():
                continue
            record = json.loads(raw)
            latest[str(record.get("trial_id"))] = record
    return list(latest.values())


class _ResultStore:
    """Appends one JSON line per finished trial, durable at once."""

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        self._repair_tail()
        self.finished: dict[str, dict[str, Any]] = {
            str(r["trial_id"]): r
            for r in read_results(path)
            if r.get("status") != "error"
        }
        self._stream = path.open("a", encoding="utf-8")

    def _repair_tail(self) -> None:
        # A process killed mid-write leaves a partial last line; drop it so the
        # next append starts on a line of its own.
        if not self.path.exists() or self.path.stat().st_size == 0:
            return
        data = self.path.read_bytes()
        if not data.endswith(b"\n"):
            cut = data.rfind(b"\n") + 1
            with self.path.open("r+b") as stream:
                stream.truncate(cut)

    def append(self, record: Mapping[str, Any]) -> None:
        self._stream.write(json.dumps(record, sort_keys=True) + "\n")
        self._stream.flush()
        os.fsync(self._stream.fileno())

    def close(self) -> None:
        self._stream.close()


def _safe_run(trial_fn: TrialFn, trial: TrialSpec) -> dict[str, Any]:
    """Run one trial; any exception becomes an error record, never a crash."""
    start = time.perf_counter()
    try:
        result = dict(trial_fn(trial))
    except BaseException as exc:  # a crashed trial must not stop the others
        if isinstance(exc, KeyboardInterrupt):
            raise
        result = {
            "status": "error",
            "error": {
                "type": type(exc).__name__,
                "message": str(exc),
                "traceback": traceback.format_exc(limit=20),
            },
            "wall_time_s": time.perf_counter() - start,
        }
    return {**_identity(trial), **result}


def _identity(trial: TrialSpec) -> dict[str, Any]:
    return {
        "trial_id": trial.trial_id,
        "scene": trial.scene,
        "object": trial.object,
        "index": trial.index,
        "seed": trial.seed,
    }


def _crash_record(trial: TrialSpec, message: str) -> dict[str, Any]:
    return {
        **_identity(trial),
        "status": "error",
        "error": {"type": "WorkerCrashed", "message": message, "traceback": ""},
    }


def run_campaign(
    trials: Iterable[TrialSpec],
    out_dir: str | Path,
    *,
    trial_fn: TrialFn,
    workers: int = 1,
    backend: Backend = "process",
    address: str | None = None,
    progress: bool = True,
) -> CampaignSummary:
    """Run the campaign's unfinished trials and append their results.

    Args:
        trials: all trials of the campaign (from :func:`plan_trials`).
        out_dir: output directory; ``trials.jsonl`` is created or resumed there.
        trial_fn: runs one trial and returns its result (a picklable module-level
            function for the process and Ray backends).
        workers: parallel workers (processes; for Ray, the local CPUs to start
            with when no ``address`` is given).
        backend: ``"process"`` (a local process pool) or ``"ray"``.
        address: a Ray cluster address (``ray://...`` or ``auto``); ``None``
            starts a local Ray instance.
        progress: show a progress bar on stderr.

    Returns:
        What this call did.

    Raises:
        InputError: bad worker count, or Ray requested but not installed.
    """
    if workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    all_trials = list(trials)
    ids = [t.trial_id for t in all_trials]
    if len(set(ids)) != len(ids):
        raise InputError("the campaign has duplicate trial ids")
    store = _ResultStore(Path(out_dir) / RESULTS_FILE)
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

    def record(result: dict[str, Any]) -> None:
        nonlocal errors
        store.append(result)
        errors += result.get("status") == "error"
        bar.set_postfix_str(f"{result['trial_id']}: {result.get('status')}")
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
    )


def _run_pool(
    pending: list[TrialSpec],
    trial_fn: TrialFn,
    workers: int,
    record: Callable[[dict[str, Any]], None],
) -> None:
    """Local process pool; a dead worker breaks the pool, which is rebuilt.

    When a worker dies every trial still in the pool fails with it, so none can be
    blamed yet: those trials are run again one at a time, each alone in the pool,
    where a death can only be the running trial's. A trial that kills its worker
    :data:`_MAX_CRASHES` times alone is recorded as an error.
    """
    # spawn, not fork: MuJoCo's GL contexts and threads do not survive a fork.
    context = multiprocessing.get_context("spawn")
    suspects: list[TrialSpec] = []
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = {pool.submit(_safe_run, trial_fn, t): t for t in pending}
        for future in cf.as_completed(futures):
            try:
                record(future.result())
            except cf.process.BrokenProcessPool:
                suspects.append(futures[future])
    crashes: dict[str, int] = {}
    while suspects:
        trial = suspects[0]
        with cf.ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
            while suspects and suspects[0] is trial:
                try:
                    result = pool.submit(_safe_run, trial_fn, trial).result()
                except cf.process.BrokenProcessPool:
                    crashes[trial.trial_id] = crashes.get(trial.trial_id, 0) + 1
                    if crashes[trial.trial_id] >= _MAX_CRASHES:
                        record(
                            _crash_record(
                                trial,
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
    pending: list[TrialSpec],
    trial_fn: TrialFn,
    workers: int,
    address: str | None,
    record: Callable[[dict[str, Any]], None],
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
        remote = ray.remote(num_cpus=1, max_retries=_MAX_CRASHES - 1)(_safe_run)
        refs = {remote.remote(trial_fn, t): t for t in pending}
        waiting = list(refs)
        while waiting:
            done, waiting = ray.wait(waiting, num_returns=1)
            for ref in done:
                trial = refs[ref]
                try:
                    record(ray.get(ref))
                except ray.exceptions.RayError as exc:
                    record(_crash_record(trial, f"{type(exc).__name__}: {exc}"))
    finally:
        if started_here:
            ray.shutdown()


def trial_spec_dict(trial: TrialSpec) -> dict[str, Any]:
    """The trial spec as a plain dict (for logs and tests)."""
    return asdict(trial)
