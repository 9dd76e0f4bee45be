"""The simulated Toyota HSR and its rooms (MuJoCo, Pinocchio, OpenCV).

Rendering defaults to the headless EGL backend (``MUJOCO_GL=egl``); set
``MUJOCO_GL`` before importing to choose another one.
"""

import os

# MuJoCo picks its GL backend when it is first imported; default to headless EGL
# so rendering works on machines without a display. A user's own choice wins.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

from world.errors import WorldError

__all__ = ("WorldError",)
