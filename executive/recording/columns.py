"""``ColumnBuffer``: samples buffered per entity, then written as a few large columns.

One ``rr.log`` call per sample costs a fraction of a millisecond, and each
``send_columns`` call becomes one chunk of the file; at the control and tick rates
of a run either way would cost seconds and make thousands of small chunks (a larger
file that the viewer loads slowly). A buffer collects the samples of each entity
and writes them with one ``send_columns`` when it holds
:attr:`ColumnBuffer.max_rows` of them, and on :meth:`ColumnBuffer.flush` (at the
end of a run and when the recording closes).

A sample (a row) gives every component of its archetype's ``columns`` factory as an
array of the row's instances: one transform, ``k`` scalars, or ``n`` contact points
(``n`` may be 0: an empty row clears the entity at that time).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import rerun as rr
from numpy.typing import ArrayLike

from executive.recording.run_recording import RunRecording

__all__ = ("ColumnBuffer", "ColumnsFactory")

#: An archetype's column factory, e.g. ``rr.Transform3D.columns``.
ColumnsFactory = Callable[..., rr.ComponentColumnList]


@dataclass(slots=True)
class _Rows:
    factory: ColumnsFactory
    times: list[float] = field(default_factory=list)
    lengths: list[int] = field(default_factory=list)
    components: dict[str, list[Any]] = field(default_factory=dict)
    texts: set[str] = field(default_factory=set)


class ColumnBuffer:
    """Buffers rows of several entities and writes them as columns.

    Args:
        recording: where to write.
        max_rows: rows per entity held before writing them.

    Raises:
        ValueError: ``max_rows`` below 1.
    """

    def __init__(self, recording: RunRecording, *, max_rows: int = 2000) -> None:
        if max_rows < 1:
            raise ValueError(f"max_rows must be >= 1, got {max_rows}")
        self._rec = recording
        self.max_rows = max_rows
        self._rows: dict[str, _Rows] = {}

    def add(
        self,
        entity: str,
        time_s: float,
        factory: ColumnsFactory,
        **components: ArrayLike | list[str],
    ) -> None:
        """Buffer one row of an entity.

        Args:
            entity: entity path.
            time_s: sim time of the row [s].
            factory: the archetype's ``columns`` (the same for every row of the
                entity), e.g. ``rr.Scalars.columns``.
            **components: each of the factory's components as the row's instances
                (equal length ``n``): numbers as arrays (``scalars=[0.1, 0.2]``,
                ``translation=[[x, y, z]]``), texts as a ``list`` of ``str``
                (``labels=["a"]``).

        Raises:
            ValueError: the components have different instance counts.
        """
        rows = self._rows.get(entity)
        if rows is None:
            rows = self._rows[entity] = _Rows(factory=factory)
        counts = {len(v) for v in components.values()}  # type: ignore[arg-type]
        if len(counts) > 1:
            raise ValueError(f"{entity}: components of one row differ in length")
        rows.times.append(float(time_s))
        rows.lengths.append(counts.pop() if counts else 0)
        for name, value in components.items():
            if isinstance(value, list) and all(isinstance(v, str) for v in value):
                rows.texts.add(name)
                rows.components.setdefault(name, []).extend(value)
            else:
                rows.components.setdefault(name, []).extend(np.asarray(value))
        if len(rows.times) >= self.max_rows:
            self._write(entity)

    def flush(self) -> None:
        """Write every buffered row."""
        for entity in list(self._rows):
            self._write(entity)

    def _write(self, entity: str) -> None:
        rows = self._rows.pop(entity, None)
        if rows is None or not rows.times:
            return
        data = {
            name: values if name in rows.texts else np.asarray(values, dtype=float)
            for name, values in rows.components.items()
        }
        columns = rows.factory(**data).partition(rows.lengths)
        self._rec.send_columns(entity, rows.times, columns)
