"""Where things go in a run's Rerun recording, and the layout the viewer opens on.

Every run recording uses these entity roots, so the blueprint finds them:

======================  ====================================================
``world/bodies/``        every body of the MuJoCo model: a transform per body
                         (``world/bodies/<body>``; static for bodies welded to
                         the world) and one static shape per geom under it
                         (``world/bodies/<body>/<geom>``)
``world/contacts/``      the robot's contacts (and the object's with the
                         table): ``points`` and force ``arrows`` at every tick
``world/object/``        the object: point cloud and estimate at detection,
                         the true pose (``world/object/true``) at every tick
``world/hand/``,         planned and executed hand paths, the base's path
``world/base/``
``camera/rgb``,          the head camera's colour and depth images (at each
``camera/depth``         detection and at the failure)
``camera/overview``      the scene's overview camera at the failure
``plots/<group>/``       time series, one view per group (:data:`PLOT_VIEWS`)
``tree/status/``         one state lane per node, by node path
                         (``tree/status/<node path>``)
``tree/lanes/``          the same lanes named in preorder
                         (``tree/lanes/<index>_<node.path>``), for the view
``tree/structure``       the tree drawn as text, and the run's result
``events/tree``          status transitions, as text
``events/failures``      typed failures, as text (warnings; the run's failure
                         is an error)
======================  ====================================================

The timeline is :data:`SIM_TIMELINE` (sim seconds).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import rerun.blueprint as rrb

from executive.recording.contacts import CONTACT_KINDS

__all__ = (
    "CAMERA_DEPTH",
    "CAMERA_OVERVIEW",
    "CAMERA_RGB",
    "CONTACT_WINDOW_S",
    "EVENTS",
    "EVENTS_FAILURES",
    "EVENTS_RECOVERY",
    "EVENTS_TREE",
    "OBJECT_TRUE",
    "PLOTS",
    "PLOT_BASE_VELOCITY",
    "PLOT_FINGERS",
    "PLOT_FORCES",
    "PLOT_GRIPPER",
    "PLOT_HAND",
    "PLOT_JOINTS",
    "PLOT_SAFETY",
    "PLOT_TORQUE",
    "PLOT_VIEWS",
    "PLOT_WHOLEBODY",
    "SIM_TIMELINE",
    "TREE_LANES",
    "TREE_STATUS",
    "TREE_STRUCTURE",
    "WORLD",
    "WORLD_BODIES",
    "WORLD_CONTACTS",
    "Framing",
    "default_blueprint",
)

#: The timeline every run entity is logged on [s of sim time].
SIM_TIMELINE = "sim_time"

WORLD = "world"
WORLD_BODIES = "world/bodies"
WORLD_CONTACTS = "world/contacts"
OBJECT_TRUE = "world/object/true"
CAMERA_RGB = "camera/rgb"
CAMERA_DEPTH = "camera/depth"
CAMERA_OVERVIEW = "camera/overview"
PLOTS = "plots"
PLOT_HAND = "plots/hand"
PLOT_WHOLEBODY = "plots/wholebody"
PLOT_FORCES = "plots/forces"
PLOT_TORQUE = "plots/torque"
PLOT_SAFETY = "plots/safety"
PLOT_GRIPPER = "plots/gripper"
PLOT_FINGERS = "plots/fingers"
PLOT_BASE_VELOCITY = "plots/base_velocity"
PLOT_JOINTS = "plots/joints"
TREE_STATUS = "tree/status"
TREE_LANES = "tree/lanes"
TREE_STRUCTURE = "tree/structure"
EVENTS = "events"
EVENTS_TREE = "events/tree"
EVENTS_FAILURES = "events/failures"
EVENTS_PLAN = "events/plan"
EVENTS_RECOVERY = "events/recovery"

#: How long the 3-D view keeps drawing a contact [s]: one tick at 10 Hz, so a
#: collision sampled between ticks (at the control rate) is still drawn at the tick
#: that reports it, and a tick's contacts show until the next tick's.
CONTACT_WINDOW_S = 0.099

#: One time-series view per quantity: (entity root, view name with units).
PLOT_VIEWS: tuple[tuple[str, str], ...] = (
    (PLOT_FORCES, "forces [N]: wrist; true robot-furniture contact"),
    (PLOT_SAFETY, "safety stop: arm efforts [N, N m] and bumper [N] with limits"),
    (PLOT_HAND, "hand path planned vs executed [m]"),
    (PLOT_WHOLEBODY, "m_cap, sigma_min with sigma_l, sigma_h [1]"),
    (PLOT_FINGERS, "finger contact forces [N]"),
    (PLOT_GRIPPER, "gripper opening [m]"),
    (PLOT_BASE_VELOCITY, "base velocity [m/s, rad/s]"),
    (PLOT_TORQUE, "wrist torque [N m]"),
    (PLOT_JOINTS, "joints [m, rad]"),
)


@dataclass(frozen=True, slots=True, kw_only=True)
class Framing:
    """Where the 3-D view's eye starts, in the world frame.

    Attributes:
        eye_m: the eye's position (3,) [m].
        target_m: the point it looks at and orbits around (3,) [m].
    """

    eye_m: tuple[float, float, float]
    target_m: tuple[float, float, float]


def default_blueprint(
    *, lanes: Sequence[str] = (), framing: Framing | None = None
) -> rrb.Blueprint:
    """Return the layout a run recording opens on.

    Left: the 3-D world (the model's bodies, contacts, the object's true pose and
    estimate, the paths), framed on ``framing``, with each contact drawn for
    :data:`CONTACT_WINDOW_S` after it, above the head camera's RGB and
    depth and the overview camera. Right: the node state lanes, then one plot per
    quantity (:data:`PLOT_VIEWS`), then the event log and the tree as tabs. The
    time panel starts on :data:`SIM_TIMELINE`.

    Args:
        lanes: the lane entities in tree preorder
            (:func:`executive.recording.tree_recorder.lane_entities`); empty: every
            lane under :data:`TREE_LANES`. The viewer sorts lanes by name, so the
            names carry the order; the list only fixes the view's contents.
        framing: the eye's start (e.g.
            :func:`executive.recording.framing.workspace_framing`); ``None``: the
            viewer's own (the scene's bounding box).

    Returns:
        The blueprint (pass it to
        :class:`executive.recording.run_recording.RunRecording`).
    """
    eye = None
    if framing is not None:
        eye = rrb.EyeControls3D(
            kind=rrb.Eye3DKind.Orbital,
            position=framing.eye_m,
            look_target=framing.target_m,
            eye_up=(0.0, 0.0, 1.0),
        )
    window = rrb.VisibleTimeRange(
        SIM_TIMELINE,
        start=rrb.TimeRangeBoundary.cursor_relative(seconds=-CONTACT_WINDOW_S),
        end=rrb.TimeRangeBoundary.cursor_relative(),
    )
    world = rrb.Spatial3DView(
        origin=WORLD,
        name="world (MuJoCo bodies, contacts, true and estimated object)",
        eye_controls=eye,
        background=(250, 250, 250),
        overrides={
            f"/{WORLD_CONTACTS}/{kind}/{part}": window
            for kind in CONTACT_KINDS
            for part in ("points", "forces")
        },
    )
    cameras = rrb.Horizontal(
        rrb.Spatial2DView(origin=CAMERA_RGB, name="head camera RGB"),
        rrb.Spatial2DView(origin=CAMERA_DEPTH, name="head camera depth [m]"),
        rrb.Spatial2DView(origin=CAMERA_OVERVIEW, name="overview (at failure)"),
    )
    plots = rrb.Grid(
        *(rrb.TimeSeriesView(origin=root, name=name) for root, name in PLOT_VIEWS),
        grid_columns=2,
    )
    tree = rrb.StateTimelineView(
        origin=TREE_LANES,
        contents=[f"+ {lane}" for lane in lanes] if lanes else "$origin/**",
        name="tree (preorder)",
    )
    right = rrb.Vertical(
        tree,
        plots,
        rrb.Tabs(
            rrb.TextLogView(origin=EVENTS, name="events"),
            rrb.TextDocumentView(origin=TREE_STRUCTURE, name="tree"),
        ),
        row_shares=[3, 5, 1],
    )
    left = rrb.Vertical(world, cameras, row_shares=[3, 1])
    return rrb.Blueprint(
        rrb.Horizontal(left, right, column_shares=[5, 4]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=SIM_TIMELINE, state="collapsed"),
    )
