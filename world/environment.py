"""What this machine offers the simulation: library versions and headless rendering."""

from __future__ import annotations

import os
from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio

__all__ = ("EnvironmentReport", "check_environment")

_PROBE_XML = """
<mujoco>
  <worldbody>
    <light pos="0 0 2"/>
    <geom type="box" size=".1 .1 .1" rgba="1 0 0 1"/>
    <camera name="probe" pos="0 -1 0.3" xyaxes="1 0 0 0 0 1"/>
  </worldbody>
</mujoco>
"""


@dataclass(frozen=True, slots=True, kw_only=True)
class EnvironmentReport:
    """Versions and the outcome of a tiny offscreen render.

    Attributes:
        mujoco_version: MuJoCo's version string.
        pinocchio_version: Pinocchio's version string.
        gl_backend: the ``MUJOCO_GL`` backend in use.
        render_ok: whether a 64x48 frame rendered with something visible in it.
        render_error: the error text when rendering failed, else ``None``.
    """

    mujoco_version: str
    pinocchio_version: str
    gl_backend: str
    render_ok: bool
    render_error: str | None


def check_environment() -> EnvironmentReport:
    """Render one small frame offscreen and report the libraries found.

    Returns:
        The report; rendering failures are reported, not raised.
    """
    error: str | None = None
    ok = False
    try:
        model = mujoco.MjModel.from_xml_string(_PROBE_XML)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        with mujoco.Renderer(model, 48, 64) as renderer:
            renderer.update_scene(data, "probe")
            frame = renderer.render()
        ok = bool(np.asarray(frame)[..., 0].max() > 0)
        if not ok:
            error = "the probe frame came back black"
    except Exception as exc:  # any GL failure is the answer here
        error = f"{type(exc).__name__}: {exc}"
    return EnvironmentReport(
        mujoco_version=mujoco.__version__,
        pinocchio_version=pinocchio.__version__,
        gl_backend=os.environ.get("MUJOCO_GL", "(default)"),
        render_ok=ok,
        render_error=error,
    )
