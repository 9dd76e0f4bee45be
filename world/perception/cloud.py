"""Point clouds from one RGB-D frame: depth pixels back-projected into the world.

A pixel ``(u, v)`` (column, row) with depth ``z`` along the optical axis is the point
``((u - cx) z / fx, (v - cy) z / fy, z)`` of the optical frame (z forward, x right,
y down); ``T_world_camera`` takes it to the world. Only the frame's own data are
used: the image, the depth, the intrinsics and the camera pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world.robot.readings import RGBDFrame

__all__ = ("PointCloud", "point_cloud")


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PointCloud:
    """Valid depth pixels of a frame on a regular pixel grid, as world points.

    The grid keeps every ``stride``-th row and column of the image; pixels without
    a depth return are marked invalid, not dropped, so that image neighbourhoods
    stay intact for clustering.

    Attributes:
        stride: pixel step of the grid [px].
        points_world: world points, ``float64 (rows, cols, 3)`` [m]; NaN where
            there is no return.
        valid: where the sensor returned a depth, ``bool (rows, cols)``.
        rgb: colour of each grid pixel, ``uint8 (rows, cols, 3)``.
        depth_m: depth along the optical axis, ``float32 (rows, cols)`` [m]
            (0 without a return).
        pixels_uv: the image column and row of each grid cell, ``int32
            (rows, cols, 2)``.
        camera_world: the optical centre in the world, (3,) [m].
    """

    stride: int
    points_world: NDArray[np.float64]
    valid: NDArray[np.bool_]
    rgb: NDArray[np.uint8]
    depth_m: NDArray[np.float32]
    pixels_uv: NDArray[np.int32]
    camera_world: NDArray[np.float64]

    def __post_init__(self) -> None:
        for name in ("points_world", "valid", "rgb", "depth_m", "pixels_uv"):
            getattr(self, name).setflags(write=False)

    @property
    def shape(self) -> tuple[int, int]:
        """Grid shape (rows, cols)."""
        rows, cols = self.valid.shape
        return rows, cols

    @property
    def n_valid(self) -> int:
        """Number of grid pixels with a depth return."""
        return int(np.count_nonzero(self.valid))


def point_cloud(frame: RGBDFrame, *, stride: int = 1) -> PointCloud:
    """Back-project a frame's depth into world points on a pixel grid.

    Args:
        frame: one head RGB-D frame (image, depth, intrinsics ``K``, camera pose).
        stride: keep every ``stride``-th row and column [px], >= 1.

    Returns:
        The grid of world points.

    Raises:
        ValueError: ``stride`` < 1 or image and depth of different sizes.
    """
    if stride < 1:
        raise ValueError(f"stride must be >= 1, got {stride}")
    if frame.rgb.shape[:2] != frame.depth_m.shape:
        raise ValueError(
            f"rgb {frame.rgb.shape[:2]} and depth {frame.depth_m.shape} differ in size"
        )
    K = frame.K
    fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    depth = np.ascontiguousarray(frame.depth_m[::stride, ::stride], dtype=np.float32)
    rows, cols = depth.shape
    v = np.arange(rows, dtype=np.int32) * stride
    u = np.arange(cols, dtype=np.int32) * stride
    uu, vv = np.meshgrid(u, v)
    z = depth.astype(np.float64)
    valid = np.isfinite(z) & (z > 0.0)
    x_c = (uu - cx) * z / fx
    y_c = (vv - cy) * z / fy
    R = frame.T_world_camera[:3, :3]
    t = frame.T_world_camera[:3, 3]
    cam = np.stack([x_c, y_c, z], axis=-1)
    world = cam @ R.T + t
    world[~valid] = np.nan
    return PointCloud(
        stride=stride,
        points_world=world,
        valid=valid,
        rgb=np.ascontiguousarray(frame.rgb[::stride, ::stride]),
        depth_m=depth,
        pixels_uv=np.stack([uu, vv], axis=-1).astype(np.int32),
        camera_world=np.array(t, dtype=np.float64),
    )
