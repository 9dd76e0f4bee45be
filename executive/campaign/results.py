"""A campaign's results file, ``trials.jsonl``: one JSON line per finished trial.

Lines are appended and synced the moment a trial finishes (:class:`ResultStore`),
so an interrupted campaign loses nothing; :func:`read_results` reads them back as
typed records, the last line of a trial id winning (an error later re-run).
"""

from __future__ import annotations

import gzip
import json
import os
from pathlib import Path

from executive.trial.record import TrialError, TrialRecord, record_from_json

__all__ = (
    "RESULTS_FILE",
    "ResultStore",
    "TrialResult",
    "read_results",
    "results_file",
)

#: Name of the results file inside the campaign's output directory.
RESULTS_FILE = "trials.jsonl"
#: The same, compressed (how docs/results/ ships finished campaigns).
RESULTS_FILE_GZ = RESULTS_FILE + ".gz"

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


def read_results(path: str | Path) -> list[TrialResult]:
    """Read a ``trials.jsonl`` file, tolerating a last line cut off mid-write.

    Args:
        path: the results file (missing means no results yet); a ``.gz`` name is
            read compressed.

    Returns:
        One record per complete line, in file order; for a trial id that appears
        more than once (an error later re-run), the last line wins.
    """
    path = Path(path)
    if not path.exists():
        return []
    latest: dict[str, TrialResult] = {}
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt", encoding="utf-8") as stream:
        for raw in stream:
            if not raw.endswith("\n"):
                break  # cut off by an interruption; it will be re-run
            if not raw.strip():
                continue
            record = record_from_json(json.loads(raw))
            latest[record.trial_id] = record
    return list(latest.values())


class ResultStore:
    """Appends one JSON line per finished trial, durable at once.

    Args:
        path: the results file (created, or resumed).
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        self._repair_tail()
        self.finished: dict[str, TrialRecord] = {
            r.trial_id: r for r in read_results(path) if isinstance(r, TrialRecord)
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
