"""Where a campaign's results came from: ``DIR/campaign.json``.

``lucy campaign`` writes one entry per invocation (a resumed campaign has several):
the campaign file and its SHA-256, the task tree and its hash, the tree's
arguments, the seeds, the primitive library, the Lucy version and git commit, the
date it started and ended, the machine's cores and the workers it used, and the
command line. The report prints them (:func:`provenance_lines`), so two reports
can be told apart by more than their numbers.

Campaign directories written before the manifest existed still get a provenance
section, from what each trial record carries (task, arguments, seeds, version and
commit); it says the rest is unknown.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import hashlib
import json
import os
import platform
import sys
from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from common import REPO_ROOT, __version__
from common.errors import InputError
from common.version import source_commit
from executive.campaign.spec import CampaignSpec
from executive.trial.record import TrialRecord

__all__ = (
    "MANIFEST_FILE",
    "CampaignRun",
    "file_sha256",
    "provenance_lines",
    "read_manifest",
    "record_run",
)

MANIFEST_FILE = "campaign.json"
#: The primitive library trials use without ``library:`` or ``--library``.
SHIPPED_LIBRARY = "configs/primitives/library.yaml"


def file_sha256(path: str | Path) -> str:
    """The SHA-256 of a file's bytes, hex."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _repo_relative(path: Path) -> str:
    path = path.resolve()
    try:
        return str(path.relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


@dataclass(frozen=True, slots=True, kw_only=True)
class CampaignRun:
    """One ``lucy campaign`` invocation on a directory.

    Attributes:
        campaign_file: the campaign file (relative to the repository inside it).
        campaign_sha256: its SHA-256.
        name: the campaign's name.
        task: the task tree file.
        task_sha256: its SHA-256.
        args: the tree's arguments.
        seeds: the per-cell seeds.
        library: the primitive library file, or ``None`` for the shipped one.
        library_sha256: its SHA-256 (the shipped one's too), or ``""``.
        lucy_version: the Lucy version.
        commit: the git commit (``+dirty`` with local changes) or ``unknown``.
        started: UTC start, ISO 8601.
        finished: UTC end, ISO 8601, or ``""`` while running (or if it died).
        cores: the machine's CPU count.
        workers: worker processes used.
        backend: ``process`` or ``ray``.
        limit: ``--limit`` if given.
        command: the command line.
        python: the Python version.
        platform: the operating system and machine.
    """

    campaign_file: str
    campaign_sha256: str
    name: str
    task: str
    task_sha256: str
    args: dict[str, Any]
    seeds: tuple[int, ...]
    library: str | None
    library_sha256: str
    lucy_version: str
    commit: str
    started: str
    finished: str
    cores: int
    workers: int
    backend: str
    limit: int | None
    command: str
    python: str
    platform: str

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> CampaignRun:
        """Read one entry (keys this version does not know are ignored)."""
        known = {f: data.get(f) for f in cls.__dataclass_fields__}
        known["seeds"] = tuple(known.get("seeds") or ())
        known["args"] = dict(known.get("args") or {})
        return cls(**known)  # type: ignore[arg-type]


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def read_manifest(out_dir: str | Path) -> list[CampaignRun]:
    """The runs recorded in ``DIR/campaign.json`` (``[]`` when there is none).

    Raises:
        InputError: the file is not a manifest Lucy wrote.
    """
    path = Path(out_dir) / MANIFEST_FILE
    if not path.exists():
        return []
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return [CampaignRun.from_json(run) for run in data["runs"]]
    except (json.JSONDecodeError, KeyError, TypeError) as exc:
        raise InputError(
            f"{path}: not a campaign manifest ({exc})",
            fix=f"remove {MANIFEST_FILE}; the report then reads the trial records",
        ) from None


def _write(out_dir: Path, runs: Sequence[CampaignRun]) -> None:
    path = out_dir / MANIFEST_FILE
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(
        json.dumps({"runs": [asdict(r) for r in runs]}, indent=1) + "\n",
        encoding="utf-8",
    )
    os.replace(tmp, path)  # a crash leaves the old manifest, never half a new one


class record_run:
    """Append this invocation to ``DIR/campaign.json``; stamp its end on exit.

    Args:
        out_dir: the campaign directory (created if needed).
        spec: the campaign.
        campaign_file: the campaign file.
        task: the resolved task tree file.
        library: the resolved primitive library, or ``None`` for the shipped one.
        workers, backend, limit: how it runs.
    """

    def __init__(
        self,
        out_dir: str | Path,
        spec: CampaignSpec,
        *,
        campaign_file: Path,
        task: Path,
        library: Path | None,
        workers: int,
        backend: str,
        limit: int | None,
    ) -> None:
        self._dir = Path(out_dir)
        shipped = REPO_ROOT / SHIPPED_LIBRARY
        self.run = CampaignRun(
            campaign_file=_repo_relative(campaign_file),
            campaign_sha256=file_sha256(campaign_file),
            name=spec.name,
            task=_repo_relative(task),
            task_sha256=file_sha256(task),
            args=dict(sorted(spec.args.items())),
            seeds=tuple(spec.seeds),
            library=None if library is None else _repo_relative(library),
            library_sha256=file_sha256(library or shipped)
            if (library or shipped).exists()
            else "",
            lucy_version=__version__,
            commit=source_commit(),
            started=_now(),
            finished="",
            cores=os.cpu_count() or 1,
            workers=workers,
            backend=backend,
            limit=limit,
            command=" ".join(["lucy", *sys.argv[1:]]),
            python=platform.python_version(),
            platform=f"{platform.system()} {platform.machine()}",
        )
        self._runs: list[CampaignRun] = []

    def __enter__(self) -> CampaignRun:
        self._dir.mkdir(parents=True, exist_ok=True)
        self._runs = [*read_manifest(self._dir), self.run]
        _write(self._dir, self._runs)
        return self.run

    def __exit__(self, *exc: object) -> None:
        self._runs[-1] = dataclasses.replace(self.run, finished=_now())
        _write(self._dir, self._runs)


def _counted(values: Sequence[str]) -> str:
    counts = Counter(values)
    if len(counts) == 1:
        return f"`{next(iter(counts))}`"
    return ", ".join(f"`{v}` ({n} trials)" for v, n in sorted(counts.items()))


def provenance_lines(out_dir: str | Path, records: Sequence[TrialRecord]) -> list[str]:
    """The report's provenance section (Markdown lines).

    Args:
        out_dir: the campaign directory.
        records: its finished trial records.
    """
    runs = read_manifest(out_dir)
    lines = ["## Provenance", ""]
    if runs:
        last = runs[-1]
        hashes = {(r.campaign_file, r.campaign_sha256) for r in runs}
        lines += [
            f"- Campaign file: `{last.campaign_file}` (SHA-256 "
            f"`{last.campaign_sha256[:16]}`)"
            + (
                f"; **changed between runs**: {len(hashes)} versions"
                if len(hashes) > 1
                else ""
            ),
            f"- Task tree: `{last.task}` (SHA-256 `{last.task_sha256[:16]}`); "
            f"arguments: {_fmt_args(last.args)}",
            f"- Seeds: {', '.join(map(str, last.seeds))} (in every cell)",
            f"- Primitive library: `{last.library or SHIPPED_LIBRARY}`"
            + (
                f" (SHA-256 `{last.library_sha256[:16]}`)"
                if last.library_sha256
                else ""
            ),
        ]
        for k, run in enumerate(runs, 1):
            lines.append(
                f"- Run {k}: Lucy {run.lucy_version}, commit `{run.commit}`, "
                f"{run.started} to {run.finished or '(did not finish)'}, "
                f"{run.workers} worker(s) ({run.backend}) on {run.cores} cores, "
                f"{run.platform}, Python {run.python}"
                + (f", --limit {run.limit}" if run.limit else "")
                + f": `{run.command}`"
            )
    else:
        lines.append(
            f"No {MANIFEST_FILE} (this campaign ran before `lucy campaign` wrote "
            "one): from the trial records only; campaign file, date and cores are "
            "unknown."
        )
    if records:
        lines += [
            f"- Trial records: task {_counted([r.task for r in records])}; "
            f"arguments {_counted([_fmt_args(dict(r.args)) for r in records])}",
            f"- Written by: {_counted([r.provenance.lucy_version for r in records])}"
            f" at commit {_counted([r.provenance.commit for r in records])}",
        ]
    lines.append("")
    return lines


def _fmt_args(args: dict[str, Any]) -> str:
    if not args:
        return "none (the tree's defaults)"
    return ", ".join(f"{k}={v}" for k, v in sorted(args.items()))
