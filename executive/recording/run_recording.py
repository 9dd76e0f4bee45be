"""A run's Rerun recording: an ``.rrd`` file written in sim time.

:class:`RunRecording` wraps one ``rerun.RecordingStream`` saving to a file, with
typed helpers for what runs log (scalars, 3-D point sets and paths, images, depth,
text, time-series columns, transforms). Entity roots and the layout are in
:mod:`executive.recording.blueprint`; the tree's statuses are logged by
:class:`executive.recording.tree_recorder.TreeRecorder`. World-specific entities
(bodies, contacts, sensing, camera, paths) are logged by their owners through these
helpers, or through :attr:`RunRecording.stream` for archetypes not wrapped here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from types import TracebackType
from typing import Literal

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from numpy.typing import ArrayLike

from executive.errors import RecordingError
from executive.recording.blueprint import SIM_TIMELINE, default_blueprint

__all__ = ("RunRecording", "TextLevel", "entity_path")

#: Wall time between the stream's flushes to the file [s], and the buffer that
#: forces one earlier [bytes].
_FLUSH_TICK_S = 10.0
_FLUSH_BYTES = 16 * 2**20

#: Severity of a text event.
TextLevel = Literal["TRACE", "DEBUG", "INFO", "WARN", "ERROR", "CRITICAL"]


def entity_path(*parts: str) -> str:
    """Join path parts into an entity path, escaping each part.

    Args:
        *parts: names; each may contain characters Rerun reserves (``#``, spaces).

    Returns:
        ``"a/b/c"`` with each part escaped for Rerun.
    """
    return "/".join(rr.escape_entity_path_part(p) for p in parts)


class RunRecording:
    """One ``.rrd`` file for one run, logged on the sim-time timeline.

    Call :meth:`set_time` before logging what happened at that sim time; static
    data (:meth:`document` with ``static=True``) has no time. Close it (or use it
    as a context manager) to flush the file.

    Args:
        path: the ``.rrd`` file to write (parent folders are created).
        recording_id: identifies the run (e.g. ``"grasp-noodles-dining-seed3"``).
        application_id: the Rerun application (all Lucy runs share one).
        blueprint: the layout; default
        :func:`executive.recording.blueprint.default_blueprint`.

    Raises:
        RecordingError: the file cannot be created.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        recording_id: str,
        application_id: str = "lucy",
        blueprint: rrb.Blueprint | None = None,
    ) -> None:
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise RecordingError(f"cannot create {self.path.parent}: {exc}") from exc
        # A run is written to a file and read afterwards: flushing rarely (not every
        # 200 ms of wall time, Rerun's default) makes fewer, larger chunks, a
        # smaller file that the viewer loads faster.
        self._stream = rr.RecordingStream(
            application_id,
            recording_id=recording_id,
            batcher_config=rr.ChunkBatcherConfig(
                flush_tick=_FLUSH_TICK_S, flush_num_bytes=_FLUSH_BYTES
            ),
        )
        self._stream.save(
            self.path,
            default_blueprint=blueprint
            if blueprint is not None
            else default_blueprint(),
        )
        self._closed = False
        self._close_hooks: list[Callable[[], None]] = []

    def add_close_hook(self, hook: Callable[[], None]) -> None:
        """Call ``hook()`` when the recording closes, before the file is flushed.

        Recorders that sample the simulation between ticks detach themselves here,
        so a recorder never outlives its recording (the rig and its Sim do).

        Args:
            hook: called once, with no arguments.
        """
        self._close_hooks.append(hook)

    @property
    def stream(self) -> rr.RecordingStream:
        """The underlying stream, for archetypes the helpers do not wrap."""
        return self._stream

    def set_time(self, sim_time_s: float) -> None:
        """Log what follows at this sim time.

        Args:
            sim_time_s: sim time [s].
        """
        self._live().set_time(SIM_TIMELINE, duration=float(sim_time_s))

    def scalar(self, entity: str, value: float) -> None:
        """Log one scalar (a time-series point).

        Args:
            entity: entity path, e.g. ``"plots/m_cap"``.
            value: the value.
        """
        self._log(entity, rr.Scalars(float(value)))

    def send_columns(
        self, entity: str, times_s: ArrayLike, columns: rr.ComponentColumnList
    ) -> None:
        """Log many rows of one entity in one call (fast; one chunk).

        Args:
            entity: entity path.
            times_s: sim time of each row, shape ``(n,)`` [s].
            columns: the rows' components, partitioned into ``n`` rows (an
                archetype's ``columns(...).partition(lengths)``).
        """
        times = np.asarray(times_s, dtype=np.float64).ravel()
        if not len(times):
            return
        self._live().send_columns(
            entity,
            indexes=[rr.TimeColumn(SIM_TIMELINE, duration=times)],
            columns=columns,
        )

    def series(
        self,
        entity: str,
        names: Sequence[str],
        *,
        colors: ArrayLike | None = None,
    ) -> None:
        """Name (and colour) an entity's series for the plot legend (static).

        Args:
            entity: entity path of scalars.
            names: one legend name per series, with its unit (``"x [m]"``).
            colors: one RGB(A) colour per series, or ``None`` for the viewer's.
        """
        self._log(entity, rr.SeriesLines(names=list(names), colors=colors), static=True)

    def transform(
        self,
        entity: str,
        translation_m: ArrayLike,
        quaternion_xyzw: ArrayLike,
        *,
        static: bool = False,
    ) -> None:
        """Log an entity's pose relative to its parent entity.

        Args:
            entity: entity path.
            translation_m: position (3,) [m].
            quaternion_xyzw: orientation, a unit quaternion in Rerun's ``xyzw``
                order (MuJoCo's is ``wxyz``).
            static: log without time (a pose that never changes).
        """
        self._log(
            entity,
            rr.Transform3D(
                translation=np.asarray(translation_m, dtype=np.float64),
                quaternion=rr.Quaternion(
                    xyzw=np.asarray(quaternion_xyzw, dtype=np.float64)
                ),
            ),
            static=static,
        )

    def points3d(
        self,
        entity: str,
        positions_m: ArrayLike,
        *,
        colors: ArrayLike | None = None,
        radii_m: float | None = None,
        labels: list[str] | None = None,
    ) -> None:
        """Log a 3-D point set, e.g. an object's point cloud.

        Args:
            entity: entity path under ``world/``.
            positions_m: points, shape ``(n, 3)`` [m].
            colors: RGB(A) per point ``(n, 3|4)`` uint8, or one colour.
            radii_m: point radius [m].
            labels: one label per point, or one for all.

        Raises:
            RecordingError: ``positions_m`` is not ``(n, 3)``.
        """
        points = _points(positions_m, entity)
        self._log(
            entity,
            rr.Points3D(points, colors=colors, radii=radii_m, labels=labels),
        )

    def path3d(
        self,
        entity: str,
        positions_m: ArrayLike,
        *,
        color: ArrayLike | None = None,
        radius_m: float | None = None,
    ) -> None:
        """Log a 3-D polyline, e.g. a planned or executed hand path.

        Args:
            entity: entity path under ``world/``.
            positions_m: the path's points in order, shape ``(n, 3)`` [m].
            color: one RGB(A) colour.
            radius_m: line radius [m].

        Raises:
            RecordingError: ``positions_m`` is not ``(n, 3)``.
        """
        points = _points(positions_m, entity)
        self._log(entity, rr.LineStrips3D([points], colors=color, radii=radius_m))

    def image(self, entity: str, rgb: ArrayLike) -> None:
        """Log a colour image.

        Args:
            entity: entity path, e.g. :data:`executive.recording.blueprint.CAMERA_RGB`.
            rgb: shape ``(height, width, 3)``, uint8.

        Raises:
            RecordingError: wrong shape.
        """
        pixels = np.asarray(rgb)
        if pixels.ndim != 3 or pixels.shape[2] != 3:
            raise RecordingError(
                f"{entity}: an RGB image has shape (h, w, 3), got {pixels.shape}"
            )
        self._log(entity, rr.Image(pixels, color_model="RGB"))

    def depth(self, entity: str, depth_m: ArrayLike) -> None:
        """Log a depth image.

        Args:
            entity: entity path, e.g.
            :data:`executive.recording.blueprint.CAMERA_DEPTH`.
            depth_m: shape ``(height, width)``, depth along the optical axis [m].

        Raises:
            RecordingError: wrong shape.
        """
        depth = np.asarray(depth_m, dtype=np.float32)
        if depth.ndim != 2:
            raise RecordingError(
                f"{entity}: a depth image has shape (h, w), got {depth.shape}"
            )
        self._log(entity, rr.DepthImage(depth, meter=1.0))

    def text(self, entity: str, text: str, *, level: TextLevel = "INFO") -> None:
        """Log one text event.

        Args:
            entity: entity path under ``events/``.
            text: the message.
            level: its severity.
        """
        self._log(entity, rr.TextLog(text, level=level))

    def document(self, entity: str, markdown: str, *, static: bool = True) -> None:
        """Log a markdown document (static by default: shown at every time).

        Args:
            entity: entity path.
            markdown: the text.
            static: log without time.
        """
        self._log(
            entity,
            rr.TextDocument(markdown, media_type=rr.MediaType.MARKDOWN),
            static=static,
        )

    def _live(self) -> rr.RecordingStream:
        if self._closed:
            raise RecordingError(f"recording {self.path} is closed")
        return self._stream

    def _log(
        self, entity: str, archetype: rr.AsComponents, *, static: bool = False
    ) -> None:
        self._live().log(entity, archetype, static=static)

    def close(self) -> None:
        """Run the close hooks, flush and close the file.

        Logging afterwards raises RecordingError. Closing twice does nothing.
        """
        if self._closed:
            return
        hooks, self._close_hooks = self._close_hooks, []
        try:
            for hook in hooks:
                hook()
        finally:
            self._stream.flush()
            self._stream.disconnect()
            self._closed = True

    def __enter__(self) -> RunRecording:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


def _points(positions_m: ArrayLike, entity: str) -> np.ndarray:
    points = np.asarray(positions_m, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise RecordingError(
            f"{entity}: 3-D points have shape (n, 3), got {points.shape}"
        )
    return points
