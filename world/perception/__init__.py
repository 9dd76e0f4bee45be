"""Perception: objects on a table from one head RGB-D frame, in the world frame.

Only the robot's sensor data are used (image, depth, intrinsics, camera pose);
ground truth stays with :class:`world.Referee`. Typical use::

    from world.perception import Perception, PerceptionParams, NotDetected

    perception = Perception(PerceptionParams(correction="extent"))
    result = perception.detect(hsr.rgbd(), rng=np.random.default_rng(0))
    if isinstance(result, NotDetected):
        ...  # the skill fails with FailureReason.not_detected
    else:
        goal = result.position_world  # (3,) [m]

Notation: ``*_world`` arrays are in the world (odometry) frame, metres; the grid is
the image sampled every ``pixel_stride`` pixels; eq. (8) is the paper's centroid,
the mean of an object's visible points. docs/perception.md has the details and the
measured errors.
"""

from world.perception.appearance import (
    HISTOGRAM_BINS,
    AppearanceFeatures,
    AppearanceModel,
    ObjectAppearance,
    appearance_features,
    learn_appearance,
)
from world.perception.arrangement import (
    Arrangement,
    arrange_objects,
    build_arrangement,
)
from world.perception.box import OrientedBox, fit_oriented_box
from world.perception.cloud import PointCloud, point_cloud
from world.perception.clusters import ClusterSettings
from world.perception.detection import (
    CentroidCorrection,
    Detection,
    NotDetected,
    NotDetectedReason,
)
from world.perception.faults import PerceptionFaults
from world.perception.gaze import HeadAngles, head_angles_to_look_at, look_at
from world.perception.perception import Perception, PerceptionParams
from world.perception.plane import Plane, PlaneSearch, find_support_plane
from world.perception.segmentation import ObjectCandidate, Segmentation
from world.perception.training import (
    learn_appearance_from_views,
    render_training_views,
    table_view_target,
)

__all__ = (
    "HISTOGRAM_BINS",
    "AppearanceFeatures",
    "AppearanceModel",
    "Arrangement",
    "CentroidCorrection",
    "ClusterSettings",
    "Detection",
    "HeadAngles",
    "NotDetected",
    "NotDetectedReason",
    "ObjectAppearance",
    "ObjectCandidate",
    "OrientedBox",
    "Perception",
    "PerceptionFaults",
    "PerceptionParams",
    "Plane",
    "PlaneSearch",
    "PointCloud",
    "Segmentation",
    "appearance_features",
    "arrange_objects",
    "build_arrangement",
    "find_support_plane",
    "fit_oriented_box",
    "head_angles_to_look_at",
    "learn_appearance",
    "learn_appearance_from_views",
    "look_at",
    "point_cloud",
    "render_training_views",
    "table_view_target",
)
