"""The demonstrator's ArUco grid board: its printed texture, and finding its pose.

The board is a ``cv2.aruco.GridBoard`` (OpenCV >= 4.7 object API: ``GridBoard``,
``ArucoDetector``, ``Board.matchImagePoints``) printed on a plate with a white
margin. Its frame (the *board frame*) has the origin at the plate's centre, x to the
right and y up as read from the front, and z out of the printed face. (OpenCV's own
board frame has its origin at the top-left marker corner, y down and z into the
board; :class:`MarkerBoard` converts.)

:meth:`MarkerBoard.locate` finds the markers in an image (sub-pixel corners),
matches their corners to the board, and solves the perspective-n-point problem:
IPPE for a planar target (Collins and Bartoli 2014), refined by Levenberg-Marquardt
on the reprojection error.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from world.demonstrator.spec import BoardSpec

__all__ = ("BoardSighting", "MarkerBoard")

#: Board frame from OpenCV's board frame: flip y and z.
_R_BOARD_CV = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class BoardSighting:
    """The board found in one image.

    Attributes:
        T_camera_board: pose of the board frame in the camera's optical frame,
            (4, 4) [m].
        n_markers: markers detected and used.
        reprojection_rms_px: root mean square reprojection error of the used
            corners [px].
    """

    T_camera_board: NDArray[np.float64]
    n_markers: int
    reprojection_rms_px: float

    def __post_init__(self) -> None:
        self.T_camera_board.setflags(write=False)


class MarkerBoard:
    """A printed ArUco grid board.

    Args:
        spec: the board's layout.
        min_markers: fewest markers for a pose; fewer give no sighting.
        max_reprojection_rms_px: a pose with a larger reprojection error is
            rejected [px].
    """

    def __init__(
        self,
        spec: BoardSpec,
        *,
        min_markers: int = 3,
        max_reprojection_rms_px: float = 2.0,
    ) -> None:
        self._spec = spec
        self._min_markers = min_markers
        self._max_rms = max_reprojection_rms_px
        self._dictionary = cv2.aruco.getPredefinedDictionary(
            getattr(cv2.aruco, spec.dictionary)
        )
        cols, rows = spec.markers
        ids = np.arange(spec.first_marker_id, spec.first_marker_id + cols * rows)
        self._board = cv2.aruco.GridBoard(
            (cols, rows),
            spec.marker_length_m,
            spec.separation_m,
            self._dictionary,
            ids.astype(np.int32),
        )
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        self._detector = cv2.aruco.ArucoDetector(self._dictionary, params)
        width, height = spec.grid_size_m
        self._centre_cv = np.array([0.5 * width, 0.5 * height, 0.0])

    @property
    def spec(self) -> BoardSpec:
        """The layout."""
        return self._spec

    @property
    def marker_ids(self) -> tuple[int, ...]:
        """The board's marker ids, row by row from the top left."""
        return tuple(int(i) for i in np.asarray(self._board.getIds()).ravel())

    def texture(self) -> NDArray[np.uint8]:
        """The printed face, margin included: ``uint8 (H, W, 3)``, top row first.

        Its pixels map onto the plate linearly: column 0 at the plate's left edge
        (board x = -width / 2), row 0 at its top edge (board y = +height / 2).
        """
        s = self._spec
        ppm = s.texture_px_per_m
        width, height = s.grid_size_m
        size = (round(width * ppm), round(height * ppm))
        # marginSize > 0 trips an ROI assertion in OpenCV 5.1; pad afterwards.
        grid = self._board.generateImage(size, None, 0, 1)
        margin = round(s.margin_m * ppm)
        face = cv2.copyMakeBorder(
            grid, margin, margin, margin, margin, cv2.BORDER_CONSTANT, value=255
        )
        return np.ascontiguousarray(np.repeat(face[:, :, None], 3, axis=2))

    def locate(
        self, rgb: NDArray[np.uint8], K: NDArray[np.float64]
    ) -> BoardSighting | None:
        """Find the board in an image and estimate its pose.

        Args:
            rgb: the image, ``uint8 (H, W, 3)``.
            K: pinhole intrinsics (3, 3) [px] (no lens distortion).

        Returns:
            The sighting, or ``None`` when fewer than ``min_markers`` markers are
            found or the pose does not reproject within the limit.
        """
        gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
        corners, ids, _ = self._detector.detectMarkers(gray)
        if ids is None or len(ids) < self._min_markers:
            return None
        object_cv, image = self._board.matchImagePoints(corners, ids)
        if object_cv is None or len(object_cv) < 4 * self._min_markers:
            return None
        obj = (object_cv.reshape(-1, 3) - self._centre_cv) @ _R_BOARD_CV.T
        img = image.reshape(-1, 2).astype(np.float64)
        ok, rvec, tvec = cv2.solvePnP(obj, img, K, None, flags=cv2.SOLVEPNP_IPPE)
        if not ok:
            return None
        rvec, tvec = cv2.solvePnPRefineLM(obj, img, K, None, rvec, tvec)
        projected, _ = cv2.projectPoints(obj, rvec, tvec, K, None)
        rms = float(np.sqrt(np.mean(np.sum((projected.reshape(-1, 2) - img) ** 2, 1))))
        if rms > self._max_rms:
            return None
        T = np.eye(4)
        T[:3, :3] = cv2.Rodrigues(rvec)[0]
        T[:3, 3] = tvec.ravel()
        return BoardSighting(
            T_camera_board=T, n_markers=len(ids), reprojection_rms_px=rms
        )
