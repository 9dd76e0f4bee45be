"""A campaign's results file, ``trials.jsonl``: one JSON line per finished trial.

Lines are appended and synced the moment a trial finishes (:class:`ResultStore`),
so an interrupted campaign loses nothing; :func:`read_results` reads them back as
typed records, the last line of a trial id winning (an error later re-run).
"""

from __future__ import annotations

import gzip
import json
import os
from dataclasses import dataclass
from pathlib import Path

from executive.trial.record import TrialError, TrialRecord, record_from_json

__all__ = (
    "DAMAGED_FILE",
    "RESULTS_FILE",
    "ResultStore",
    "ResultsRead",
    "TrialResult",
    "read_results",
    "read_results_checked",
    "results_file",
)

#: Name of the results file inside the campaign's output directory.
RESULTS_FILE = "trials.jsonl"
#: The same, compressed (how docs/results/ ships finished campaigns).
RESULTS_FILE_GZ = RESULTS_FILE + ".gz"
#: Where damaged lines of the results file are kept when a campaign resumes.
DAMAGED_FILE = "trials.damaged.jsonl"

#: One line of the results file.
TrialResult = TrialRecord | TrialError


def results_file(out_dir: str | Path) -> Path | None:
    """A campaign directory's results file: ``trials.jsonl``, else its ``.gz``.

    Args:
        out_dir: the campaign directory.

    Returns:
        The file, or ``None`` when the directory has neither.
    """
    for name in (RESULTS_FILE, RESULTS_FILE_GZ):
        path = Path(out_dir) / name
        if path.is_file():
            return path
    return None


@dataclass(frozen=True, slots=True, kw_only=True)
class ResultsRead:
    """What a results file held.

    Attributes:
        records: one record per good line; for a trial id that appears more than
            once (an error later re-run), the last line wins.
        damaged: 1-based numbers of lines that are not a record (cut off, not
            JSON, or not the shape of a record); their trials are run again.
        cut_off: the last line was cut off mid-write (an interrupted campaign).
    """

    records: tuple[TrialResult, ...]
    damaged: tuple[int, ...] = ()
    cut_off: bool = False


def read_results_checked(path: str | Path) -> ResultsRead:
    """Read a results file line by line; a damaged line is noted, never fatal.

    Args:
        path: the results file (missing means no results yet); a ``.gz`` name is
            read compressed.

    Returns:
        The records and the numbers of the damaged lines.
    """
    path = Path(path)
    if not path.exists():
        return ResultsRead(records=())
    latest: dict[str, TrialResult] = {}
    damaged: list[int] = []
    cut_off = False
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt", encoding="utf-8", errors="replace") as stream:
        for number, raw in enumerate(stream, start=1):
            if not raw.endswith("\n"):
                cut_off = True  # an interruption mid-write; the trial runs again
                break
            if not raw.strip():
                continue
            try:
                record = record_from_json(json.loads(raw))
            except (ValueError, KeyError, TypeError, AttributeError):
                damaged.append(number)
                continue
            latest[record.trial_id] = record
    return ResultsRead(
        records=tuple(latest.values()), damaged=tuple(damaged), cut_off=cut_off
    )


def read_results(path: str | Path) -> list[TrialResult]:
    """Read a ``trials.jsonl`` file's records, skipping damaged lines.

    Args:
        path: the results file (missing means no results yet); a ``.gz`` name is
            read compressed.

    Returns:
        One record per good line (see :func:`read_results_checked`).
    """
    return list(read_results_checked(path).records)


class ResultStore:
    """Appends one JSON line per finished trial, durable at once.

    On opening, a partial last line (a kill mid-write) is dropped and damaged lines
    anywhere are moved to ``trials.damaged.jsonl`` beside it (kept, not lost);
    their trials are not finished, so the campaign runs them again.

    Args:
        path: the results file (created, or resumed).

    Attributes:
        damaged: the 1-based line numbers moved aside on opening.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        self._repair_tail()
        read = read_results_checked(path)
        self.damaged = read.damaged
        if read.damaged:
            self._set_aside(read.damaged)
        self.finished: dict[str, TrialRecord] = {
            r.trial_id: r for r in read.records if isinstance(r, TrialRecord)
        }
        self._stream = path.open("a", encoding="utf-8")

    def _set_aside(self, damaged: tuple[int, ...]) -> None:
        lines = self.path.read_text(encoding="utf-8", errors="replace").splitlines(
            keepends=True
        )
        bad = set(damaged)
        aside = self.path.with_name(DAMAGED_FILE)
        with aside.open("a", encoding="utf-8") as stream:
            for number in damaged:
                stream.write(
                    json.dumps({"line": number, "text": lines[number - 1]}) + "\n"
                )
        kept = [line for n, line in enumerate(lines, start=1) if n not in bad]
        temporary = self.path.with_name(self.path.name + ".tmp")
        temporary.write_text("".join(kept), encoding="utf-8")
        os.replace(temporary, self.path)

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

    def append(self, record: TrialResult) -> None:
        """Write one record and sync it to disk.

        Args:
            record: a finished trial or an error.
        """
        self._stream.write(json.dumps(record.to_json(), sort_keys=True) + "\n")
        self._stream.flush()
        os.fsync(self._stream.fileno())

    def close(self) -> None:
        """Close the file."""
        self._stream.close()
