"""What a skill receives in ``setup``: the clock, the random generator, the world.

Skills never read the wall clock and never create a random generator; both come
from the :class:`SkillContext` the executive hands to every node before the first
tick (STYLE principle 9).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from primitives import PrimitiveLibrary
from skills.errors import SkillInputError, SkillSetupError
from world import HSR, HSRKinematics
from world.errors import UnknownNameError
from world.navigation import RoomMap
from world.perception import Perception
from world.wholebody.server import WholeBodyServer

__all__ = ("Clock", "RobotHandles", "SkillContext")


@runtime_checkable
class Clock(Protocol):
    """Simulation time, the only time a skill may read."""

    def now(self) -> float:
        """Return the current sim time [s]; constant within one tick."""
        ...


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class RobotHandles:
    """What a robot skill acts and senses through; never the referee.

    Attributes:
        hsr: the robot interface (joint states, odometry, camera, gripper, contact
            sensing; base, arm, head and gripper commands).
        server: the whole-body action server (motions, arm configurations, base
            poses).
        perception: object detection from head RGB-D frames.
        library: the primitive library (skill -> primitive by context).
        kinematics: the robot's own kinematic model (head gaze, grasp frames).
        room_map: the map of the room with its named places (``move_to``), or
            ``None``.
    """

    hsr: HSR
    server: WholeBodyServer
    perception: Perception
    library: PrimitiveLibrary
    kinematics: HSRKinematics
    room_map: RoomMap | None = None

    def check_configurations(self, node: str, names: Iterable[str | None]) -> None:
        """Raise for the first of ``names`` the robot file does not define.

        Args:
            node: the skill node asking (named in the error).
            names: configuration names; ``None`` entries (an unset option) are
                skipped.

        Raises:
            SkillInputError: an unknown name, with the valid ones.
        """
        for name in names:
            if name is None:
                continue
            try:
                self.hsr.configuration(name)
            except UnknownNameError as exc:
                raise SkillInputError(node, exc) from exc


@dataclass(frozen=True, slots=True, kw_only=True)
class SkillContext:
    """The handles every skill may use, fixed for one run.

    The executive builds one context per run and passes it to ``setup`` of every
    node (``node.setup(context=context)``). Skills keep the handles they need and
    check them in :meth:`skills.skill.Skill.on_setup`.

    Attributes:
        clock: sim time; in a run it reads the simulation's own time
            (``executive.runner.SimClock``).
        rng: the run's random generator, seeded from the scenario; the only source
            of randomness a skill may use.
        robot: the robot's handles, or ``None`` for trees without robot skills
            (tree machinery tests); robot skills take them with :meth:`require_robot`
            in ``on_setup``, so a missing robot fails before the first tick.
    """

    clock: Clock
    rng: np.random.Generator
    robot: RobotHandles | None = None

    def require_robot(self, skill: str) -> RobotHandles:
        """The robot handles, for a skill that needs them.

        Args:
            skill: the asking node's name, for the message.

        Raises:
            SkillSetupError: the context has no robot.
        """
        if self.robot is None:
            raise SkillSetupError(
                skill, "needs the robot (SkillContext(robot=RobotHandles(...)))"
            )
        return self.robot
