"""Demonstrations recorded in simulation by tracking a marker board (ArUco).

``spec`` (demonstration files), ``path`` (the board's path over time), ``board``
(the printed board and its pose from an image), ``body`` (the board-carrying body
in the scene), ``recorder`` (recording a demonstration to CSV).
"""

from world.demonstrator.board import (
    BoardSighting,
    MarkerBoard,
)
from world.demonstrator.body import (
    DEMONSTRATOR_BODY,
    Demonstrator,
    add_demonstrator,
    build_demo_scene,
)
from world.demonstrator.path import (
    DemonstratorPath,
)
from world.demonstrator.recorder import (
    CSV_COLUMNS,
    DEMO_FRAME,
    R_SITE_GRASP,
    RecorderParams,
    Recording,
    pose_to_xyzrpy,
    record_demonstration,
    write_demonstration_csv,
)
from world.demonstrator.spec import (
    BoardSpec,
    DemoSpec,
    PlacementSpec,
    PoseSpec,
    WaypointSpec,
    load_demo_spec,
)

__all__ = (
    "CSV_COLUMNS",
    "DEMONSTRATOR_BODY",
    "DEMO_FRAME",
    "R_SITE_GRASP",
    "BoardSighting",
    "BoardSpec",
    "DemoSpec",
    "Demonstrator",
    "DemonstratorPath",
    "MarkerBoard",
    "PlacementSpec",
    "PoseSpec",
    "RecorderParams",
    "Recording",
    "WaypointSpec",
    "add_demonstrator",
    "build_demo_scene",
    "load_demo_spec",
    "pose_to_xyzrpy",
    "record_demonstration",
    "write_demonstration_csv",
)
