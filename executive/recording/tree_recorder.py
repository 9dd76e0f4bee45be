"""A run observer that logs the tree to a :class:`RunRecording`.

Per run it logs the tree drawn as text (static), one state lane per node
(``tree/status/<node path>``, a ``StateChange`` at each transition), the
transitions and the typed failures as text events, and the result. Add it to the
runner's observers: ``Runner(..., observers=[TreeRecorder(recording)])``.

The viewer's state-timeline view orders lanes by entity path, children before
their parent, whatever the blueprint lists; so the lanes the layout shows are a
second, flat copy named in preorder (``tree/lanes/<index>_<node.path>``,
:func:`lane_entities`): the root first, then each subtree in order, as the tree is
drawn. ``tree/status/<node path>`` stays the lane to read by node path.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import py_trees
import rerun as rr
from py_trees.common import Status

from executive.recording.blueprint import (
    EVENTS_FAILURES,
    EVENTS_RECOVERY,
    EVENTS_TREE,
    TREE_LANES,
    TREE_STATUS,
    TREE_STRUCTURE,
)
from executive.recording.run_recording import RunRecording, entity_path
from executive.runner import RunResult, RunStart, TickRecord
from skills.failure import NODE_PATH_SEPARATOR

__all__ = ("STATUS_COLORS", "TreeRecorder", "lane_entities", "status_entity")

#: Lane colour per status (RGBA): grey, amber, green, red.
STATUS_COLORS: dict[Status, int] = {
    Status.INVALID: 0x9E9E9EFF,
    Status.RUNNING: 0xFFB300FF,
    Status.SUCCESS: 0x43A047FF,
    Status.FAILURE: 0xE53935FF,
}


def status_entity(node: str) -> str:
    """Return the entity path of a node's state lane.

    Args:
        node: the node path (``"grasp_object/retry/detect"``).

    Returns:
        ``"tree/status/grasp_object/retry/detect"``, each name escaped.
    """
    return f"{TREE_STATUS}/" + entity_path(*node.split(NODE_PATH_SEPARATOR))


def lane_entities(node_paths: Sequence[str]) -> tuple[str, ...]:
    """Return the entity paths of the preorder lanes, one per node.

    Args:
        node_paths: every node's path in preorder (``RunStart.node_paths``).

    Returns:
        ``"tree/lanes/<index>_<node.path>"`` per node, in the same order; the index
        is zero-padded so that sorting the names keeps the order, and the path's
        separators become dots (one flat entity per lane, no nesting).
    """
    width = len(str(max(len(node_paths) - 1, 0)))
    return tuple(
        f"{TREE_LANES}/"
        + entity_path(f"{i:0{width}d}_" + ".".join(path.split(NODE_PATH_SEPARATOR)))
        for i, path in enumerate(node_paths)
    )


class TreeRecorder:
    """Logs node statuses, failures and the result of one run.

    Args:
        recording: where to log; the caller closes it after the run.
    """

    def __init__(self, recording: RunRecording) -> None:
        self._recording = recording
        self._paths: tuple[str, ...] = ()
        self._lanes: tuple[tuple[str, str], ...] = ()
        self._previous: tuple[Status, ...] = ()

    def on_start(self, start: RunStart) -> None:
        """Log the tree's structure and every lane's style."""
        self._paths = start.node_paths
        self._lanes = tuple(
            zip(
                (status_entity(p) for p in self._paths),
                lane_entities(self._paths),
                strict=True,
            )
        )
        self._previous = ()
        tree = py_trees.display.ascii_tree(start.root, show_status=False)
        self._recording.document(
            TREE_STRUCTURE,
            "# Task tree\n\n```text\n" + tree + "```\n\n"
            f"Tick rate {start.settings.tick_rate_hz:g} Hz, "
            f"budget {start.settings.budget_s:g} s of sim time.\n",
        )
        states = [status.value for status in STATUS_COLORS]
        style = rr.StateConfiguration(
            values=states,
            labels=[s.lower() for s in states],
            colors=np.array(list(STATUS_COLORS.values()), dtype=np.uint32),
        )
        for entities in self._lanes:
            for entity in entities:
                self._recording.stream.log(entity, style, static=True)

    def on_tick(self, record: TickRecord) -> None:
        """Log the lanes that changed, the transitions and the fresh failures."""
        self._recording.set_time(record.sim_time_s)
        previous = self._previous or (None,) * len(record.statuses)
        for path, entities, before, after in zip(
            self._paths, self._lanes, previous, record.statuses, strict=True
        ):
            if before == after:
                continue
            for entity in entities:
                self._recording.stream.log(entity, rr.StateChange(state=after.value))
            if before is not None:
                self._recording.text(
                    EVENTS_TREE,
                    f"{path}: {before.value} -> {after.value}",
                    level="WARN" if after == Status.FAILURE else "DEBUG",
                )
        self._previous = record.statuses
        for failure in record.failures:
            self._recording.text(
                EVENTS_FAILURES,
                f"{failure.reason.value} at {failure.node}: {failure.message}",
                level="WARN",
            )
        for attempt in record.recoveries:
            if attempt.started_s == record.sim_time_s:
                self._recording.text(
                    EVENTS_RECOVERY,
                    f"recovery {attempt.attempt} of {attempt.recover}: "
                    f"{attempt.reason.value} at {attempt.failed_node} -> running "
                    f"{attempt.branch}",
                    level="WARN",
                )
            if attempt.ended_s == record.sim_time_s:
                ended = (
                    f" ({attempt.branch_failure.value})"
                    if attempt.branch_failure is not None
                    else ""
                )
                self._recording.text(
                    EVENTS_RECOVERY,
                    f"recovery {attempt.attempt} of {attempt.recover} "
                    f"{attempt.outcome}{ended} after {attempt.duration_s:.1f} s",
                    level="INFO" if attempt.outcome == "helped" else "WARN",
                )

    def on_finish(self, result: RunResult) -> None:
        """Log the result as an event and next to the tree."""
        end_s = result.start_sim_time_s + result.sim_time_s
        self._recording.set_time(end_s)
        if result.failure is None:
            text = f"run SUCCESS after {result.sim_time_s:.3f} s of sim time"
            self._recording.text(EVENTS_FAILURES, text, level="INFO")
        else:
            failure = result.failure
            text = (
                f"run FAILURE: {failure.reason.value} at {failure.node} "
                f"(t = {failure.sim_time_s:.3f} s): {failure.message}"
            )
            self._recording.text(EVENTS_FAILURES, text, level="ERROR")
        self._recording.document(
            f"{TREE_STRUCTURE}/result",
            f"# Result\n\n{text}\n\n{result.ticks} ticks, "
            f"{result.wall_time_s:.3f} s of wall time, "
            f"{len(result.failures_seen)} typed failure(s) seen, "
            f"{len(result.recoveries)} recovery(ies) run "
            f"({sum(r.outcome == 'helped' for r in result.recoveries)} helped).\n",
        )
