"""Read a run's ``.rrd`` back with Rerun's own Python reader, and verify the file.

Rerun (0.46) reads recordings with ``rerun.chunk.RrdReader``: a file holds stores
(the recording and its blueprint), each a stream of chunks; a chunk belongs to one
entity and converts to an Arrow record batch whose columns are the timelines
(``sim_time`` is an Arrow duration in ns) and the components
(``"Scalars:scalars"``, ``"TextLog:text"``, ``"Transform3D:translation"``, ...).
:class:`RecordingReader` loads the chunks once and answers what tests ask: which
entities exist, which archetypes they hold (static or over time), their scalars,
texts, transforms, points, arrows or images over sim time, and the blueprint's
views (:class:`ViewInfo`). :func:`verify_recording` runs ``rerun rrd verify``.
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

__all__ = ("RecordingReader", "TimedText", "ViewInfo", "verify_recording")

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


@dataclass(frozen=True, slots=True, kw_only=True)
class ViewInfo:
    """One view of the recording's blueprint.

    Attributes:
        kind: the view class (``"3D"``, ``"2D"``, ``"TimeSeries"``,
            ``"StateTimeline"``, ``"TextLog"``, ``"TextDocument"``).
        name: its display name.
        origin: its space origin (entity path).
        contents: its contents query lines, in order.
        properties: the view's property components
            (``"EyeControls3D:look_target"`` -> value).
    """

    kind: str
    name: str
    origin: str
    contents: tuple[str, ...]
    properties: dict[str, Any]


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
            blueprints = reader.blueprints()
            self.has_blueprint: bool = bool(blueprints)
            chunks = reader.stream(store=store).to_chunks()
            blueprint_chunks = (
                reader.stream(store=blueprints[0]).to_chunks() if blueprints else []
            )
        except (OSError, ValueError, RuntimeError) as exc:
            raise RecordingError(f"cannot read {self.path}: {exc}") from exc
        self._chunks: dict[str, list[Chunk]] = defaultdict(list)
        for chunk in chunks:
            self._chunks[chunk.entity_path.lstrip("/")].append(chunk)
        self._blueprint: dict[str, dict[str, Any]] = defaultdict(dict)
        for chunk in blueprint_chunks:
            batch = chunk.to_record_batch()
            for field in batch.schema:
                if (field.metadata or {}).get(b"rerun:kind") == b"data":
                    cells = [c for c in batch.column(field.name).to_pylist() if c]
                    if cells:
                        self._blueprint[chunk.entity_path.lstrip("/")][field.name] = (
                            cells[-1]
                        )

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

    def archetypes(self, entity: str, *, static: bool | None = None) -> tuple[str, ...]:
        """Return the archetype names logged on one entity (``"Points3D"``).

        Args:
            entity: entity path.
            static: only those logged static (``True``) or over time
                (``False``); ``None``: both.
        """
        names: set[str] = set()
        for chunk in self._entity(entity):
            if static is not None and chunk.is_static != static:
                continue
            for field in chunk.to_record_batch().schema:
                if (field.metadata or {}).get(b"rerun:kind") == b"data":
                    names.add(field.name.split(":", 1)[0])
        return tuple(sorted(names))

    def entities_under(self, root: str) -> tuple[str, ...]:
        """Return the entities at or below ``root`` (``"world/bodies"``), sorted.

        Args:
            root: an entity path prefix, without the trailing ``/``.
        """
        prefix = root.strip("/")
        return tuple(
            p for p in self.entity_paths if p == prefix or p.startswith(prefix + "/")
        )

    def rows(self, entity: str, component: str) -> tuple[tuple[float | None, Any], ...]:
        """Return one component's cells over sim time.

        Args:
            entity: entity path.
            component: the column, e.g. ``"Transform3D:translation"``.

        Returns:
            ``(sim_time_s or None for static, cell)`` rows, static first, then in
            time order; a cell is the list of the row's instances.
        """
        rows = list(self._column(entity, component))
        return tuple(sorted(rows, key=lambda r: (r[0] is not None, r[0] or 0.0)))

    def scalar_rows(self, entity: str) -> tuple[np.ndarray, np.ndarray]:
        """Return an entity's scalars over sim time, every series of it.

        Args:
            entity: entity path logged with ``Scalars`` of ``k`` values a row.

        Returns:
            ``(sim_time_s (n,), values (n, k))`` in time order.
        """
        rows = self.rows(entity, "Scalars:scalars")
        times = np.array([np.nan if t is None else t for t, _ in rows])
        values = np.array([[float(v) for v in cell] for _, cell in rows])
        return times, values.reshape(len(rows), -1)

    def series_names(self, entity: str) -> tuple[str, ...]:
        """Return the legend names of an entity's series (``SeriesLines``).

        Args:
            entity: entity path.
        """
        rows = self.rows(entity, "SeriesLines:names")
        return tuple(str(n) for n in rows[-1][1]) if rows else ()

    def transforms(self, entity: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return an entity's ``Transform3D`` translations and rotations over time.

        Args:
            entity: entity path.

        Returns:
            ``(sim_time_s (n,), translations (n, 3) [m], quaternions (n, 4)
            xyzw)``, static rows first with time NaN; NaN rows where one of the
            two was not logged.
        """
        translation = dict(self.rows(entity, "Transform3D:translation"))
        quaternion = dict(self.rows(entity, "Transform3D:quaternion"))
        keys = sorted(
            set(translation) | set(quaternion),
            key=lambda t: (t is not None, t or 0.0),
        )
        times = np.array([np.nan if t is None else t for t in keys])
        nan3, nan4 = [np.nan] * 3, [np.nan] * 4
        trans = np.array([translation.get(t, [nan3])[0] for t in keys], dtype=float)
        quat = np.array([quaternion.get(t, [nan4])[0] for t in keys], dtype=float)
        return times, trans.reshape(-1, 3), quat.reshape(-1, 4)

    def points(self, entity: str) -> tuple[tuple[float | None, np.ndarray], ...]:
        """Return an entity's ``Points3D`` positions over sim time.

        Args:
            entity: entity path.

        Returns:
            ``(sim_time_s, positions (k, 3) [m])`` rows in time order.
        """
        return tuple(
            (t, np.asarray(cell, dtype=float).reshape(-1, 3))
            for t, cell in self._rows_with_empty(entity, "Points3D:positions")
        )

    def arrows(
        self, entity: str
    ) -> tuple[tuple[float | None, np.ndarray, np.ndarray], ...]:
        """Return an entity's ``Arrows3D`` over sim time.

        Args:
            entity: entity path.

        Returns:
            ``(sim_time_s, origins (k, 3) [m], vectors (k, 3))`` rows in time
            order.
        """
        origins = dict(self._rows_with_empty(entity, "Arrows3D:origins"))
        rows = []
        for t, vectors in self._rows_with_empty(entity, "Arrows3D:vectors"):
            rows.append(
                (
                    t,
                    np.asarray(origins.get(t, []), dtype=float).reshape(-1, 3),
                    np.asarray(vectors, dtype=float).reshape(-1, 3),
                )
            )
        return tuple(rows)

    def image_times(self, entity: str) -> tuple[float | None, ...]:
        """Return when an entity's images (``Image`` or ``DepthImage``) were logged.

        Args:
            entity: entity path.

        Returns:
            Sim times [s] in order.
        """
        times = [
            t
            for column in ("Image:buffer", "DepthImage:buffer")
            for t, _ in self._column(entity, column)
        ]
        return tuple(sorted(times, key=lambda t: (t is not None, t or 0.0)))

    def views(self) -> tuple[ViewInfo, ...]:
        """Return the blueprint's views, sorted by kind and name.

        Returns:
            One :class:`ViewInfo` per view (empty without a blueprint).
        """
        views: list[ViewInfo] = []
        for path, fields in self._blueprint.items():
            parts = path.split("/")
            if len(parts) != 2 or parts[0] != "view":
                continue
            properties: dict[str, Any] = {}
            for sub, sub_fields in self._blueprint.items():
                if sub.startswith(path + "/"):
                    properties.update(sub_fields)
            contents = properties.pop("ViewContents:query", [])
            views.append(
                ViewInfo(
                    kind=str(fields.get("ViewBlueprint:class_identifier", [""])[0]),
                    name=str(fields.get("ViewBlueprint:display_name", [""])[0]),
                    origin=str(fields.get("ViewBlueprint:space_origin", [""])[0]),
                    contents=tuple(str(c) for c in contents),
                    properties=properties,
                )
            )
        return tuple(sorted(views, key=lambda v: (v.kind, v.name)))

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

    def _rows_with_empty(
        self, entity: str, column: str
    ) -> list[tuple[float | None, list[Any]]]:
        """Rows of a column, empty cells (e.g. no contacts) kept, in time order."""
        rows: list[tuple[float | None, list[Any]]] = []
        for chunk in self._entity(entity):
            batch = chunk.to_record_batch()
            if column not in batch.schema.names:
                continue
            for time_s, cell in zip(
                _times(batch), batch.column(column).to_pylist(), strict=True
            ):
                if cell is not None:
                    rows.append((time_s, list(cell)))
        return sorted(rows, key=lambda r: (r[0] is not None, r[0] or 0.0))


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
