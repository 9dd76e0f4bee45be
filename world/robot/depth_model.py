r"""The head camera's depth model: what a structured-light Xtion reports for a scene.

MuJoCo renders exact depth. The HSR's Xtion (a PrimeSense PS1080 structured-light
sensor, like the first Kinect) measures the disparity of a projected infrared
pattern and reports depth that is noisy, quantised and full of holes. This module
turns the rendered depth into such a reading, one pure function on the whole
image (:func:`apply_depth_model`), with its parameters in
:class:`DepthModelParams` (``camera.depth_model`` in configs/robots/hsrb.yaml).

What is modelled, in this order (every pixel's geometry is taken from the
rendered, noise-free depth; only the reported value is noisy):

1. **Range**: outside ``depth_range_m`` the sensor reports 0 (no return).
2. **Axial noise**, Nguyen, Izadi and Lovell (2012), eq. for the axial noise of a
   Kinect, with :math:`\theta` the angle between the surface normal and the
   viewing ray:

   .. math::

       \sigma_z(z, \theta) = a + c\,(z - z_0)^2
           + \frac{g}{\sqrt{z}} \frac{\theta^2}{(\pi/2 - \theta)^2}

   with :math:`a` = 1.2 mm, :math:`c` = 1.9 mm/m², :math:`z_0` = 0.4 m,
   :math:`g` = 0.1 mm m^½ (the paper's fit on a Kinect; the angle term matters
   only beyond ~60°). It is the spread of the *reported* depth, quantisation
   included, so the Gaussian drawn before quantising has the variance left
   after the quantisation's :math:`q^2/12` (Sheppard's correction, good to ~1 %
   while the drawn noise spans 0.4 of a step or more, as it does at every
   depth with these values).
   The quadratic growth is the disparity model of Khoshelham and Elberink (2012),
   :math:`\sigma_z = z^2 \sigma_d / (f b)`; their ~4 cm at 5 m matches the fit.
3. **Disparity quantisation**: disparity :math:`d = f b / z` is measured in
   steps of ``disparity_step_px`` (1/8 px on the PS1080: Konolige and Mihelich,
   "Technical description of Kinect calibration"; Khoshelham and Elberink 2012),
   so the reported depth is :math:`f b / (k \Delta d)` for an integer :math:`k`:
   steps of :math:`\Delta z \approx z^2 \Delta d / (f b)` (3.0 mm at 1 m, 12 mm
   at 2 m with f = 554 px and b = 7.5 cm; Smisek et al. 2011 measured
   2.73 z² + 0.74 z - 0.58 mm, 2.9 mm at 1 m, on a Kinect).
4. **Holes at depth edges**: a pixel within ``edge_width_px`` of a neighbouring
   pair whose depths differ by more than ``edge_jump_fraction`` of the nearer
   depth reads 0, on both sides of the jump (the pattern's correlation window
   straddles two surfaces there).
5. **Holes at grazing angles**: where :math:`\theta` exceeds
   ``max_incidence_deg`` the pattern is too stretched to match; the pixel reads 0.
   The normal comes from the depth gradient :math:`z_u, z_v` per pixel: on each
   image axis the smaller one-sided difference to a neighbour with depth and not
   across an edge, so that a step is not read as a slope. At pixel ``(u, v)``
   :math:`n \propto (-f_x z_u, -f_y z_v, z + (u - c_x) z_u + (v - c_y) z_v)` in
   the optical frame, and :math:`\cos\theta = z / (|n| |r|)` for the ray
   :math:`r = ((u - c_x)/f_x, (v - c_y)/f_y, 1)`.

Not modelled: lateral noise and edge blur (Nguyen et al.'s lateral term),
spatially correlated noise (neighbouring pixels share the correlation window;
here every pixel draws its own), the projector's one-sided shadow beside near
objects, materials (dark, shiny or transparent surfaces return nothing or wrong
depth), sunlight, systematic depth distortion, and the frame-to-frame flicker's
temporal correlation.

References:
    Nguyen, Izadi, Lovell (2012). Modeling Kinect sensor noise for improved 3D
    reconstruction and tracking. 3DIMPVT.
    Khoshelham, Elberink (2012). Accuracy and resolution of Kinect depth data for
    indoor mapping applications. Sensors 12(2).
    Smisek, Jancosek, Pajdla (2011). 3D with Kinect. ICCV Workshops.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from common import SPEC_CONFIG

__all__ = ("DepthModelParams", "apply_depth_model", "axial_sigma_m")

NonNegativeFloat = Annotated[float, Field(ge=0.0)]
PositiveFloat = Annotated[float, Field(gt=0.0)]


@dataclass(frozen=True, slots=True, kw_only=True)
class DepthModelParams:
    """Parameters of the depth model (defaults: a Kinect-class sensor, see module).

    Attributes:
        enabled: apply the model; ``False`` reports the rendered depth (range
            limits only), for comparisons.
        sigma_offset_m: constant term of the axial noise [m].
        sigma_quadratic_m_per_m2: quadratic coefficient [m/m^2].
        sigma_reference_depth_m: depth of the quadratic's minimum [m].
        sigma_angle_m: coefficient of the grazing-angle term at z = 1 m [m] (it
            falls as 1/sqrt(z)).
        baseline_m: projector to infrared camera [m].
        disparity_step_px: smallest disparity step the sensor reports [px].
        edge_jump_fraction: a neighbouring depth jump larger than this share of
            the nearer depth is an edge [-].
        edge_width_px: pixels on each side of an edge that read 0 [px] (0: none).
        max_incidence_deg: largest angle between the surface normal and the
            viewing ray that still returns depth [deg].
    """

    __pydantic_config__ = SPEC_CONFIG

    enabled: bool = True
    sigma_offset_m: NonNegativeFloat = 0.0012
    sigma_quadratic_m_per_m2: NonNegativeFloat = 0.0019
    sigma_reference_depth_m: NonNegativeFloat = 0.4
    sigma_angle_m: NonNegativeFloat = 0.0001
    baseline_m: PositiveFloat = 0.075
    disparity_step_px: Annotated[float, Field(gt=0.0, le=1.0)] = 0.125
    edge_jump_fraction: PositiveFloat = 0.03
    edge_width_px: Annotated[int, Field(ge=0, le=20)] = 2
    max_incidence_deg: Annotated[float, Field(gt=0.0, le=90.0)] = 80.0

    def __post_init__(self) -> None:
        if self.baseline_m <= 0.0 or not 0.0 < self.disparity_step_px <= 1.0:
            raise ValueError("need baseline_m > 0 and 0 < disparity_step_px <= 1")
        if self.edge_jump_fraction <= 0.0 or self.edge_width_px < 0:
            raise ValueError("need edge_jump_fraction > 0 and edge_width_px >= 0")
        if not 0.0 < self.max_incidence_deg <= 90.0:
            raise ValueError("max_incidence_deg must be in (0, 90]")


def axial_sigma_m(
    depth_m: NDArray[np.floating] | float,
    incidence_rad: NDArray[np.floating] | float,
    params: DepthModelParams,
) -> NDArray[np.floating]:
    """Standard deviation of the reported depth (Nguyen et al. 2012) [m].

    Args:
        depth_m: depth along the optical axis [m], any shape (> 0).
        incidence_rad: angle between the surface normal and the viewing ray
            [rad], broadcastable to ``depth_m``, in [0, pi/2).
        params: the model's coefficients.

    Returns:
        ``sigma_z`` [m], the broadcast shape (float32 for float32 inputs).
    """
    z = np.asarray(depth_m)
    theta = np.asarray(incidence_rad)
    ratio = theta / (0.5 * math.pi - theta)
    return np.asarray(
        params.sigma_offset_m
        + params.sigma_quadratic_m_per_m2 * (z - params.sigma_reference_depth_m) ** 2
        + params.sigma_angle_m / np.sqrt(z) * ratio**2
    )


def apply_depth_model(
    depth_m: NDArray[np.float32],
    K: NDArray[np.float64],
    params: DepthModelParams,
    rng: np.random.Generator,
    *,
    depth_range_m: tuple[float, float],
) -> NDArray[np.float32]:
    """The depth the sensor reports for a rendered depth image.

    Args:
        depth_m: rendered depth along the optical axis, ``float32 (H, W)`` [m];
            0 or non-finite where nothing is seen.
        K: pinhole intrinsics (3, 3) [px]; ``fx`` is the disparity's focal length.
        params: the model.
        rng: draws the noise (``H * W`` normals per call when enabled, none when
            not).
        depth_range_m: (near, far) valid depth [m]; outside it the sensor
            reports 0.

    Returns:
        A new ``float32 (H, W)`` depth [m], 0 where there is no return.
    """
    near, far = depth_range_m
    z = np.asarray(depth_m, dtype=np.float32)
    valid = (z >= near) & (z <= far)  # NaN compares false: no return
    z = np.where(valid, z, np.float32(0.0))
    if not params.enabled:
        return z
    zu, edge_u = _neighbours(z, valid, 1, params.edge_jump_fraction)
    zv, edge_v = _neighbours(z, valid, 0, params.edge_jump_fraction)
    cos2 = _cos2_incidence(z, zu, zv, K)
    cos_max = math.cos(math.radians(params.max_incidence_deg))
    keep = valid & (cos2 >= np.float32(cos_max * cos_max))
    if params.edge_width_px > 0:
        keep &= ~_widen(edge_u | edge_v, params.edge_width_px)

    # Noise on the depth, then quantisation of its disparity; the drawn sigma
    # leaves room for the quantisation's own spread (step^2 / 12). Masks are
    # applied by multiplication, several times cheaper than np.where on a frame.
    fb = float(K[0, 0]) * params.baseline_m  # [px m]
    z_safe = z * keep + ~keep  # 1 m where nothing is reported: no 0 to divide by
    theta = np.minimum(_arccos(np.sqrt(cos2)), np.float32(0.5 * math.pi - 1e-3))
    sigma = axial_sigma_m(z_safe, theta, params)
    step_m = z_safe * z_safe * np.float32(params.disparity_step_px / fb)
    variance = sigma * sigma - step_m * step_m / np.float32(12.0)
    noise = rng.standard_normal(z.shape, dtype=np.float32)
    noise *= np.sqrt(np.maximum(variance, np.float32(0.0)))
    noise += z_safe
    # Disparity in steps, rounded; depth back from it. No step (a draw past
    # infinity, only possible far out) is no return.
    per_step = np.float32(fb / params.disparity_step_px)  # [m] times steps
    steps = np.rint(per_step / np.maximum(noise, np.float32(1e-6)))
    keep &= steps > 0
    reported = per_step / (steps + ~keep)
    keep &= (reported >= near) & (reported <= far)
    reported *= keep
    return np.asarray(reported, dtype=np.float32)


def _arccos(c: NDArray[np.float32]) -> NDArray[np.float32]:
    """``arccos`` of [0, 1] to 7e-5 rad (Abramowitz and Stegun 4.4.45), 4x cheaper."""
    c = np.minimum(c, np.float32(1.0))
    poly = ((-0.0187293 * c + 0.0742610) * c - 0.2121144) * c + 1.5707288
    return np.asarray(np.sqrt(1.0 - c) * poly, dtype=np.float32)


def _cos2_incidence(
    z: NDArray[np.float32],
    zu: NDArray[np.float32],
    zv: NDArray[np.float32],
    K: NDArray[np.float64],
) -> NDArray[np.float32]:
    """Squared cosine of the angle between each pixel's normal and its ray, (H, W).

    Args:
        z: depth [m], 0 without a return (the result is then 0).
        zu: depth change per pixel along the image rows (u) [m/px].
        zv: depth change per pixel along the image columns (v) [m/px].
        K: intrinsics (3, 3) [px].
    """
    fx, fy, cx, cy = (np.float32(K[i, j]) for i, j in ((0, 0), (1, 1), (0, 2), (1, 2)))
    h, w = z.shape
    u = np.arange(w, dtype=np.float32) - cx
    v = (np.arange(h, dtype=np.float32) - cy)[:, None]
    nz = u * zu
    nz += v * zv
    nz += z
    n2 = nz * nz
    a = fx * zu
    a *= a
    n2 += a
    b = fy * zv
    b *= b
    n2 += b
    n2 *= 1.0 + (u / fx) ** 2 + (v / fy) ** 2  # |r|^2
    n2 += np.float32(1e-30)  # without depth n and z are 0: 0 / tiny
    return np.asarray(z * z / n2, dtype=np.float32)


#: Stands for a difference to a pixel without depth (larger than any real one).
_NO_NEIGHBOUR = np.float32(1e6)


def _neighbours(
    z: NDArray[np.float32], valid: NDArray[np.bool_], axis: int, jump_fraction: float
) -> tuple[NDArray[np.float32], NDArray[np.bool_]]:
    """Depth gradient and depth edges along one image axis.

    Args:
        z: depth [m] (0 where not ``valid``), (H, W).
        valid: pixels with depth, (H, W).
        axis: 1 along the rows (u), 0 along the columns (v).
        jump_fraction: a neighbouring pair that differs by more than this share of
            its nearer depth is an edge.

    Returns:
        ``(gradient, edge)``: the depth change per pixel along ``axis`` [m/px],
        the smaller one-sided difference among the neighbours that have depth and
        are not across an edge (a step is not read as a slope; 0 with no such
        neighbour); and the pixels on either side of an edge, both (H, W).
    """
    if axis == 0:
        a, b, va, vb = z[:-1], z[1:], valid[:-1], valid[1:]
    else:
        a, b, va, vb = z[:, :-1], z[:, 1:], valid[:, :-1], valid[:, 1:]
    d = b - a
    ad = np.abs(d)
    pair = va & vb
    jump = pair & (ad > np.float32(jump_fraction) * np.minimum(a, b))
    usable = pair & ~jump
    d *= usable
    ad *= usable
    ad += ~usable * _NO_NEIGHBOUR
    g = np.zeros(z.shape, dtype=np.float32)
    edge = np.zeros(z.shape, dtype=bool)
    if axis == 0:
        pick = ad[1:] <= ad[:-1]  # forward (d[i]) is the smaller for row i + 1
        g[1:-1] = d[1:] * pick + d[:-1] * ~pick
        g[0], g[-1] = d[0], d[-1]
        edge[:-1] |= jump
        edge[1:] |= jump
    else:
        pick = ad[:, 1:] <= ad[:, :-1]
        g[:, 1:-1] = d[:, 1:] * pick + d[:, :-1] * ~pick
        g[:, 0], g[:, -1] = d[:, 0], d[:, -1]
        edge[:, :-1] |= jump
        edge[:, 1:] |= jump
    return g, edge


def _widen(edge: NDArray[np.bool_], width_px: int) -> NDArray[np.bool_]:
    """The pixels within ``width_px - 1`` of an edge pixel (square window)."""
    if width_px <= 1:
        return edge
    size = 2 * width_px - 1
    kernel = np.ones((size, size), np.uint8)
    return np.asarray(cv2.dilate(edge.view(np.uint8), kernel), dtype=bool)
