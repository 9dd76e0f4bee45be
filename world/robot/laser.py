"""The base laser range finder: a planar scan cast with ``mujoco.mj_multiRay``.

The real HSR-B carries a Hokuyo UST-20LX in the front of its base
(``base_range_sensor_link``, 0.1675 m ahead of and 0.1844 m above ``base_link``
in ``world/assets/hsrb/hsrb.xml``). :class:`BaseLaser` casts its beams from that
site in one ``mj_multiRay`` call: horizontally, at the site's height, at bearings
``angle_min_rad .. angle_max_rad`` about the site's x axis (the base's forward
axis, so the scan's heading is the base's yaw).

What the beams see:

* Every geom of the world that MuJoCo's ray casting counts as visible: the floor
  (never hit by a level beam), the furniture and obstacles (static) and the
  objects (free bodies). Geoms drawn fully transparent (alpha 0, like the glass
  shelf of ``dining_table_glass_shelf``) are skipped by MuJoCo's ray casting, as
  lidar beams mostly pass through glass.
* Never the robot itself: the site sits inside the laser's housing, and the arm,
  hand and torso may cross the scan plane. The beams ignore the robot's body
  (``bodyexclude``) and a beam that meets another robot geom is cast on from
  just beyond it (:meth:`BaseLaser.scan`), so it reports what lies behind, as if
  the robot were transparent (a real driver filters self-returns out).

A beam without a valid return (nothing hit up to ``range_max_m``, or a hit
closer than ``range_min_m``) reads ``inf``, as in ROS's ``sensor_msgs/LaserScan``
(REP 117: ``+inf`` for no return in range); there is no NaN in a scan. Valid
returns carry Gaussian range noise of ``range_noise_std_m`` drawn from the
caller's generator (one draw per beam and scan, hit or not, so the stream's
position does not depend on what the scan sees), clipped into the valid range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

__all__ = ("LASER_SITE", "BaseLaser", "LaserScan", "LaserSpec")

#: The laser's site in ``hsrb.xml`` (the URDF's ``base_range_sensor_link``).
LASER_SITE = "base_range_sensor_link"
#: How far past a robot geom's surface a beam is cast on [m].
_STEP_PAST_ROBOT_M = 1e-6


@dataclass(frozen=True, slots=True, kw_only=True)
class LaserSpec:
    """What the laser measures (defaults: the HSR-B's Hokuyo UST-20LX).

    Attributes:
        n_beams: beams per scan, evenly spaced from ``angle_min_rad`` to
            ``angle_max_rad`` (both included).
        angle_min_rad, angle_max_rad: bearings of the first and last beam about
            the sensor's forward axis, counter-clockwise positive [rad].
        range_min_m: returns closer than this are not reported [m].
        range_max_m: returns farther than this are not reported [m].
        range_noise_std_m: standard deviation of the Gaussian range noise [m];
            0 for exact ranges.
        site: the MuJoCo site the beams start from; its x axis is bearing 0.

    Raises:
        ValueError: fewer than 2 beams, an empty angle span, a range interval
            that is empty or starts below 0, or a negative noise.
    """

    n_beams: int = 721
    angle_min_rad: float = -2.1
    angle_max_rad: float = 2.1
    range_min_m: float = 0.05
    range_max_m: float = 60.0
    range_noise_std_m: float = 0.01
    site: str = LASER_SITE

    def __post_init__(self) -> None:
        if self.n_beams < 2:
            raise ValueError(f"n_beams must be >= 2, got {self.n_beams}")
        if not self.angle_min_rad < self.angle_max_rad:
            raise ValueError(
                f"angle_min_rad {self.angle_min_rad} must be below angle_max_rad "
                f"{self.angle_max_rad}"
            )
        if not 0.0 <= self.range_min_m < self.range_max_m:
            raise ValueError(
                f"need 0 <= range_min_m < range_max_m, got {self.range_min_m}, "
                f"{self.range_max_m}"
            )
        if not self.range_noise_std_m >= 0.0:
            raise ValueError(
                f"range_noise_std_m must be >= 0, got {self.range_noise_std_m}"
            )

    @property
    def angle_increment_rad(self) -> float:
        """Bearing between neighbouring beams [rad]."""
        return (self.angle_max_rad - self.angle_min_rad) / (self.n_beams - 1)

    def angles_rad(self) -> NDArray[np.float64]:
        """The beams' bearings about the sensor's forward axis [rad], (n_beams,)."""
        return np.linspace(self.angle_min_rad, self.angle_max_rad, self.n_beams)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class LaserScan:
    """One planar scan of the base laser.

    Arrays are read-only.

    Attributes:
        time_s: sim time of the scan [s].
        angles_rad: each beam's bearing about the sensor's forward axis,
            counter-clockwise positive [rad], ``(n_beams,)``.
        ranges_m: each beam's range from the sensor [m], ``(n_beams,)``; ``inf``
            where the beam has no valid return (nothing within
            ``range_max_m``, or a hit closer than ``range_min_m``).
        sensor_x_m, sensor_y_m: the sensor's position in the world [m].
        sensor_yaw_rad: the sensor's heading in the world (bearing 0) [rad].
        sensor_height_m: the height of the scan plane above the world's z = 0 [m].
    """

    time_s: float
    angles_rad: NDArray[np.float64]
    ranges_m: NDArray[np.float64]
    sensor_x_m: float
    sensor_y_m: float
    sensor_yaw_rad: float
    sensor_height_m: float

    @property
    def valid(self) -> NDArray[np.bool_]:
        """Which beams have a return (a finite range), ``(n_beams,)``."""
        valid: NDArray[np.bool_] = np.isfinite(self.ranges_m)
        return valid

    def points_world(self) -> NDArray[np.float64]:
        """The valid returns as points in the world frame.

        Returns:
            xy [m], ``(n, 2)`` for the n beams with a finite range, in beam order.
        """
        keep = self.valid
        r = self.ranges_m[keep]
        bearing = self.sensor_yaw_rad + self.angles_rad[keep]
        return np.column_stack(
            (
                self.sensor_x_m + r * np.cos(bearing),
                self.sensor_y_m + r * np.sin(bearing),
            )
        )


@dataclass(slots=True)
class _Buffers:
    """Reused ray-cast inputs and outputs (one scan at a time)."""

    vec: NDArray[np.float64]
    geomid: NDArray[np.int32]
    dist: NDArray[np.float64]
    origin: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    start: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    one_geom: NDArray[np.int32] = field(
        default_factory=lambda: np.zeros(1, dtype=np.int32)
    )


class BaseLaser:
    """Casts the laser's beams in a MuJoCo model.

    The robot is the kinematic tree the laser's site is on (every body whose root
    body is the site body's root); none of its geoms returns a beam.

    Args:
        model: the compiled model holding ``spec.site``.
        spec: what the laser measures.

    Raises:
        KeyError: the model has no site ``spec.site``.
    """

    def __init__(self, model: mujoco.MjModel, spec: LaserSpec | None = None) -> None:
        self._model = model
        self._spec = LaserSpec() if spec is None else spec
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, self._spec.site)
        if site < 0:
            raise KeyError(f"the model has no site {self._spec.site!r}")
        self._site = site
        self._body = int(model.site_bodyid[site])
        root = int(model.body_rootid[self._body])
        self._robot_geom: NDArray[np.bool_] = np.asarray(
            model.body_rootid[model.geom_bodyid] == root, dtype=bool
        )
        self._geom_body: list[int] = [int(b) for b in model.geom_bodyid]
        # A beam meets each robot geom about once: more re-casts than there are
        # robot geoms only guards against a beam that makes no progress (it then
        # reads as no return).
        self._max_recasts = int(np.count_nonzero(self._robot_geom)) + 1
        angles = self._spec.angles_rad()
        angles.setflags(write=False)
        self._angles = angles
        n = self._spec.n_beams
        self._buf = _Buffers(
            vec=np.zeros(3 * n),
            geomid=np.zeros(n, dtype=np.int32),
            dist=np.zeros(n),
        )

    @property
    def spec(self) -> LaserSpec:
        """What the laser measures."""
        return self._spec

    def scan(
        self, data: mujoco.MjData, rng: np.random.Generator, *, time_s: float
    ) -> LaserScan:
        """Cast every beam from the site's pose in ``data`` (after a forward pass).

        Args:
            data: the state; its ``site_xpos``/``site_xmat`` must be current (as
                after ``mj_step`` or ``mj_forward``).
            rng: draws the range noise (nothing is drawn when the noise is 0).
            time_s: the sim time to stamp the scan with [s].

        Returns:
            The scan; see :class:`LaserScan` for what an ``inf`` range means.
        """
        spec, buf = self._spec, self._buf
        origin = buf.origin
        origin[:] = data.site_xpos[self._site]
        xmat = data.site_xmat[self._site]
        yaw = math.atan2(float(xmat[3]), float(xmat[0]))
        bearing = yaw + self._angles
        vec = buf.vec.reshape(-1, 3)
        vec[:, 0] = np.cos(bearing)
        vec[:, 1] = np.sin(bearing)
        # vec[:, 2] stays 0: level beams.
        mujoco.mj_multiRay(
            self._model,
            data,
            origin,
            buf.vec,
            None,
            True,
            self._body,
            buf.geomid,
            buf.dist,
            None,
            spec.n_beams,
            spec.range_max_m,
        )
        ranges = buf.dist.copy()
        geomid = buf.geomid
        hit = geomid >= 0
        on_robot = np.zeros_like(hit)
        on_robot[hit] = self._robot_geom[geomid[hit]]
        for i in np.flatnonzero(on_robot).tolist():
            ranges[i] = self._cast_past_robot(data, i, float(ranges[i]), int(geomid[i]))
        ranges[~hit] = np.inf
        ranges[(ranges < spec.range_min_m) | (ranges > spec.range_max_m)] = np.inf
        if spec.range_noise_std_m > 0.0:
            noise = rng.normal(0.0, spec.range_noise_std_m, spec.n_beams)
            valid = np.isfinite(ranges)
            ranges[valid] = np.clip(
                ranges[valid] + noise[valid], spec.range_min_m, spec.range_max_m
            )
        ranges.setflags(write=False)
        return LaserScan(
            time_s=time_s,
            angles_rad=self._angles,
            ranges_m=ranges,
            sensor_x_m=float(origin[0]),
            sensor_y_m=float(origin[1]),
            sensor_yaw_rad=yaw,
            sensor_height_m=float(origin[2]),
        )

    def _cast_past_robot(
        self, data: mujoco.MjData, beam: int, dist_m: float, geom: int
    ) -> float:
        """Continue beam ``beam`` past the robot geom it met at ``dist_m``.

        Each re-cast starts just beyond the last hit and ignores that geom's body,
        so a beam through several robot links (hand, forearm, ...) goes on until it
        meets something else.

        Returns:
            The distance from the sensor to the first geom that is not the robot's
            [m], or ``inf`` when there is none.
        """
        buf = self._buf
        direction = buf.vec[3 * beam : 3 * beam + 3]
        start = buf.start
        for _ in range(self._max_recasts):
            start_m = dist_m + _STEP_PAST_ROBOT_M
            np.multiply(direction, start_m, out=start)
            start += buf.origin
            further = mujoco.mj_ray(
                self._model,
                data,
                start,
                direction,
                None,
                True,
                self._geom_body[geom],
                buf.one_geom,
            )
            if further < 0.0:
                return math.inf
            dist_m = start_m + further
            geom = int(buf.one_geom[0])
            if not self._robot_geom[geom]:
                return dist_m
        return math.inf
