"""Where things go in a run's Rerun recording, and the layout the viewer opens on.

Every run recording uses these entity roots, so the blueprint finds them:

=================  =========================================================
``world/``          3-D: robot frames, base path, planned and executed hand
                    paths, the object's point cloud, centroid and true pose
``camera/rgb``      the head camera's colour image at detection
``camera/depth``    its depth image [m]
``plots/``          time series: m_cap, sigma_min, per-axis hand paths, ...
``tree/status/``    one state lane per node: INVALID / RUNNING / SUCCESS /
                    FAILURE over sim time (``tree/status/<node path>``)
``tree/structure``  the tree drawn as text, and the run's result
``events/tree``     status transitions, as text
``events/failures`` typed failures, as text (warnings; the run's failure is
                    an error)
=================  =========================================================

The timeline is :data:`SIM_TIMELINE` (sim seconds).
"""

from __future__ import annotations

import rerun.blueprint as rrb

__all__ = (
    "CAMERA_DEPTH",
    "CAMERA_RGB",
    "EVENTS",
    "EVENTS_FAILURES",
    "EVENTS_TREE",
    "PLOTS",
    "SIM_TIMELINE",
    "TREE_STATUS",
    "TREE_STRUCTURE",
    "WORLD",
    "default_blueprint",
)

#: The timeline every run entity is logged on [s of sim time].
SIM_TIMELINE = "sim_time"

WORLD = "world"
CAMERA_RGB = "camera/rgb"
CAMERA_DEPTH = "camera/depth"
PLOTS = "plots"
TREE_STATUS = "tree/status"
TREE_STRUCTURE = "tree/structure"
EVENTS = "events"
EVENTS_TREE = "events/tree"
EVENTS_FAILURES = "events/failures"


def default_blueprint() -> rrb.Blueprint:
    """Return the layout a run recording opens on.

    Left: the 3-D world above the camera's RGB and depth images. Right: the node
    state lanes above the time series, then the event log and the tree as tabs.
    The time panel starts on :data:`SIM_TIMELINE`.

    Returns:
        The blueprint (pass it to
        :class:`executive.recording.run_recording.RunRecording`).
    """
    left = rrb.Vertical(
        rrb.Spatial3DView(origin=WORLD, name="world"),
        rrb.Horizontal(
            rrb.Spatial2DView(origin=CAMERA_RGB, name="head camera RGB"),
            rrb.Spatial2DView(origin=CAMERA_DEPTH, name="head camera depth"),
        ),
        row_shares=[3, 2],
    )
    right = rrb.Vertical(
        rrb.StateTimelineView(origin=TREE_STATUS, name="tree status"),
        rrb.TimeSeriesView(origin=PLOTS, name="plots"),
        rrb.Tabs(
            rrb.TextLogView(origin=EVENTS, name="events"),
            rrb.TextDocumentView(origin=TREE_STRUCTURE, name="tree"),
        ),
        row_shares=[2, 2, 1],
    )
    return rrb.Blueprint(
        rrb.Horizontal(left, right, column_shares=[1, 1]),
        rrb.TimePanel(timeline=SIM_TIMELINE),
        collapse_panels=False,
    )
