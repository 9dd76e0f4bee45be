"""``Rig``: one simulated room with the robot and everything that acts in it.

A rig is built once per (scene, object) and reset per trial: building compiles
the MuJoCo model and the Pinocchio model and opens renderers, which costs far more
than a trial's reset. Campaign workers keep a few rigs (:func:`cached_rig`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

from common import REPO_ROOT
from primitives import PrimitiveLibrary
from primitives.library import default_library_path
from skills.context import RobotHandles
from world import HSR, HSRKinematics, Sim
from world.navigation import room_map
from world.perception import AppearanceModel, Perception
from world.referee import Referee
from world.wholebody import WholeBodyServer

__all__ = ("Rig", "build_rig", "cached_rig")

#: Rigs a process keeps (a campaign worker alternates few scenes and objects).
_CACHED_RIGS = 4


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Rig:
    """A simulation with the robot, its controllers, perception and the referee.

    Attributes:
        scene: the scene name or file the rig was built for.
        object: the object id or file.
        library: the primitive library file, or ``None`` for the shipped one.
        sim: the simulation.
        robot: what skills act through (never the referee).
        referee: ground truth, for judging trials only.
    """

    scene: str
    object: str
    library: str | None
    sim: Sim
    robot: RobotHandles
    referee: Referee


def build_rig(scene: str, obj: str, library: str | None = None) -> Rig:
    """Build a rig for a scene and an object (names from ``configs/`` or paths).

    Args:
        scene: scene name or file.
        obj: object id or file.
        library: a primitive library file (``None``: configs/primitives/library.yaml).

    Returns:
        The rig; call ``rig.sim.reset(seed)`` before each trial.

    Raises:
        world.errors.UnknownNameError: an unknown scene or object name.
        common.ConfigError: a malformed file.
    """
    sim = Sim.load(scene, obj)
    hsr = HSR(sim)
    kinematics = HSRKinematics()
    server = WholeBodyServer(sim, hsr, kinematics=kinematics)
    robot = RobotHandles(
        hsr=hsr,
        server=server,
        perception=Perception(appearance=_appearance()),
        library=_library(library),
        kinematics=kinematics,
        room_map=room_map(sim.scene.scene),
    )
    return Rig(
        scene=scene,
        object=obj,
        library=library,
        sim=sim,
        robot=robot,
        referee=Referee(sim),
    )


#: The appearance model ``detect`` identifies objects by (tools/learn_appearance.py).
APPEARANCE_PATH = REPO_ROOT / "configs" / "perception" / "appearance.yaml"


@functools.lru_cache(maxsize=1)
def _appearance() -> AppearanceModel | None:
    """The learned appearance model, read once per process (``None``: no file)."""
    if not APPEARANCE_PATH.is_file():
        return None
    return AppearanceModel.load(APPEARANCE_PATH)


def _library(path: str | None) -> PrimitiveLibrary:
    """The primitive library, read once per version of its files per process.

    A library does not change after loading, so the rigs of one process share it
    (reading and validating the primitive files costs about 0.25 s per rig). The
    key holds the size and modification time of the library file and of every
    YAML file beside it (where its primitive files are): an edited file is read
    again.
    """
    file = Path(path) if path is not None else default_library_path()
    try:
        stats = [
            (p.name, p.stat()) for p in sorted({file, *file.parent.glob("*.yaml")})
        ]
        versions = tuple((name, st.st_mtime_ns, st.st_size) for name, st in stats)
    except OSError:
        return PrimitiveLibrary.load(path)  # it reports the missing file
    return _cached_library(path, str(file.resolve()), versions)


@functools.lru_cache(maxsize=4)
def _cached_library(
    path: str | None, resolved: str, versions: tuple[tuple[str, int, int], ...]
) -> PrimitiveLibrary:
    del resolved, versions  # the cache key
    return PrimitiveLibrary.load(path)


def cached_rig(scene: str, obj: str, library: str | None = None) -> Rig:
    """A rig this process keeps for reuse across trials (same as :func:`build_rig`).

    Args:
        scene: scene name or file path (the cache key).
        obj: object id or file path.
        library: a primitive library file, or ``None``.

    Returns:
        The process's rig for that pair and library.
    """
    # One key form for every call (an lru_cache keys f(a, b) and f(a, b, None)
    # apart, which built a second rig for the same scene).
    return _cached_rig(scene, obj, library)


@functools.lru_cache(maxsize=_CACHED_RIGS)
def _cached_rig(scene: str, obj: str, library: str | None) -> Rig:
    return build_rig(scene, obj, library)
