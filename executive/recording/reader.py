"""Read a run's ``.rrd`` back with Rerun's own Python reader, and verify the file.

Rerun 0.41 reads recordings with ``rerun.chunk.RrdReader``: a file holds stores
(the recording and its blueprint), each a stream of chunks; a chunk belongs to one
entity and converts to an Arrow record batch whose columns are the timelines
(``sim_time`` is an Arrow duration in ns) and the components
(``"Scalars:scalars"``, ``"TextLog:text"``, ...). :class:`RecordingReader` loads the
chunks once and answers what tests ask: which entities exist, which archetypes
they hold, their scalars or texts over sim time. :func:`verify_recording` runs
``rerun rrd verify``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from rerun.chunk import Chunk, RrdReader

from executive.errors import RecordingError
from executive.recording.blueprint import SIM_TIMELINE

__all__ = ("RecordingReader", "TimedText", "verify_recording")

_NS_PER_S = 1e9


@dataclass(frozen=True, slots=True, kw_only=True)
class TimedText:
    """One text row.

    Attributes:
        sim_time_s: when it was logged [s], or ``None`` for static data.
        text: the text.
        level: the TextLog level, or ``None`` for a document.
    """

    sim_time_s: float | None
    text: str
    level: str | None


class RecordingReader:
    """The contents of one ``.rrd`` file, loaded once.

    Entity paths are given without the leading ``/`` (as they are logged).

    Args:
        path: the file.

    Raises:
        RecordingError: the file is missing or not a readable recording.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.is_file():
            raise RecordingError(f"no recording at {self.path}")
        try:
            reader = RrdReader(self.path)
            recordings = reader.recordings()
            if not recordings:
                raise RecordingError(f"{self.path} holds no recording store")
            store = recordings[0]
            self.application_id: str = store.application_id
            self.recording_id: str = store.recording_id
            self.has_blueprint: bool = bool(reader.blueprints())
            chunks = reader.stream(store=store).to_chunks()
        except (OSError, ValueError, RuntimeError) as exc:
            raise RecordingError(f"cannot read {self.path}: {exc}") from exc
        self._chunks: dict[str, list[Chunk]] = defaultdict(list)
        for chunk in chunks:
            self._chunks[chunk.entity_path.lstrip("/")].append(chunk)

    @property
    def entity_paths(self) -> tuple[str, ...]:
        """Every entity with data, sorted (Rerun's own ``__properties`` excluded)."""
        return tuple(sorted(p for p in self._chunks if not p.startswith("__")))

    def timelines(self) -> tuple[str, ...]:
        """Every timeline any chunk uses, sorted."""
        names = {
            t
            for chunks in self._chunks.values()
            for c in chunks
            for t in c.timeline_names
        }
        return tuple(sorted(names))

    def components(self, entity: str) -> tuple[str, ...]:
        """Return the component columns logged on one entity (``"Scalars:scalars"``).

        Args:
            entity: entity path.

        Raises:
            RecordingError: no such entity; the message lists them.
        """
        names: set[str] = set()
        for chunk in self._entity(entity):
            batch = chunk.to_record_batch()
            for field in batch.schema:
                meta = field.metadata or {}
                if meta.get(b"rerun:kind") == b"data":
                    names.add(field.name)
        return tuple(sorted(names))

    def archetypes(self, entity: str) -> tuple[str, ...]:
        """Return the archetype names logged on one entity (``"Points3D"``).

        Args:
            entity: entity path.
        """
        return tuple(sorted({c.split(":", 1)[0] for c in self.components(entity)}))

    def scalars(self, entity: str) -> tuple[np.ndarray, np.ndarray]:
        """Return an entity's scalars over sim time.

        Args:
            entity: entity path logged with ``Scalars``.

        Returns:
            ``(sim_time_s, values)``, both shape ``(n,)``, in time order.
        """
        times, values = [], []
        for time_s, cell in self._column(entity, "Scalars:scalars"):
            times.append(np.nan if time_s is None else time_s)
            values.append(float(cell[0]))
        order = np.argsort(np.asarray(times), kind="stable")
        return np.asarray(times)[order], np.asarray(values)[order]

    def states(self, entity: str) -> tuple[tuple[float | None, str], ...]:
        """Return an entity's ``StateChange`` states over sim time.

        Args:
            entity: entity path (``tree/status/...``).

        Returns:
            ``(sim_time_s, state)`` rows in time order.
        """
        rows = [
            (t, str(cell[0])) for t, cell in self._column(entity, "StateChange:state")
        ]
        return tuple(sorted(rows, key=lambda row: (row[0] is not None, row[0] or 0.0)))

    def texts(self, entity: str) -> tuple[TimedText, ...]:
        """Return an entity's ``TextLog`` or ``TextDocument`` rows over sim time.

        Args:
            entity: entity path.

        Returns:
            Rows in time order (static rows first).
        """
        rows: list[TimedText] = []
        for chunk in self._entity(entity):
            batch = chunk.to_record_batch()
            names = batch.schema.names
            column = "TextLog:text" if "TextLog:text" in names else "TextDocument:text"
            if column not in names:
                continue
            texts = batch.column(column).to_pylist()
            levels = (
                batch.column("TextLog:level").to_pylist()
                if "TextLog:level" in names
                else [None] * len(texts)
            )
            for time_s, text, level in zip(_times(batch), texts, levels, strict=True):
                if text:
                    rows.append(
                        TimedText(
                            sim_time_s=time_s,
                            text=str(text[0]),
                            level=None if not level else str(level[0]),
                        )
                    )
        return tuple(
            sorted(rows, key=lambda r: (r.sim_time_s is not None, r.sim_time_s or 0.0))
        )

    def _entity(self, entity: str) -> list[Chunk]:
        key = entity.lstrip("/")
        if key not in self._chunks:
            raise RecordingError(
                f"{self.path} has no entity {entity!r}; entities: "
                + ", ".join(self.entity_paths)
            )
        return self._chunks[key]

    def _column(self, entity: str, column: str) -> Iterator[tuple[float | None, Any]]:
        for chunk in self._entity(entity):
            batch = chunk.to_record_batch()
            if column not in batch.schema.names:
                continue
            for time_s, cell in zip(
                _times(batch), batch.column(column).to_pylist(), strict=True
            ):
                if cell:
                    yield time_s, cell


def _times(batch: Any) -> list[float | None]:
    """The sim time of each row [s], ``None`` for static rows."""
    if SIM_TIMELINE not in batch.schema.names:
        return [None] * batch.num_rows
    ns = batch.column(SIM_TIMELINE).to_numpy(zero_copy_only=False).astype(np.int64)
    return [float(v) / _NS_PER_S for v in ns]


def verify_recording(path: str | Path) -> str:
    """Run ``rerun rrd verify`` on a file.

    Args:
        path: the ``.rrd`` file.

    Returns:
        The tool's report.

    Raises:
        RecordingError: the ``rerun`` command is missing or the file fails.
    """
    beside = Path(sys.executable).parent / "rerun"
    tool = str(beside) if beside.exists() else shutil.which("rerun")
    if tool is None:
        raise RecordingError(
            "the rerun command is not installed (it ships with rerun-sdk)"
        )
    done = subprocess.run(
        [tool, "rrd", "verify", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    report = (done.stdout + done.stderr).strip()
    if done.returncode != 0:
        raise RecordingError(f"rerun rrd verify failed on {path}: {report}")
    return report
