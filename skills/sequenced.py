"""``SequencedSkill``: a robot skill that runs its phases one after another."""

from __future__ import annotations

import abc
from collections.abc import Sequence
from typing import Any, TypeVar

from py_trees.common import Status

from skills.context import RobotHandles, SkillContext
from skills.skill import Skill
from skills.steps import Step
from world.robot.names import GRASP_SITE

__all__ = ("SequencedSkill",)

P = TypeVar("P")


class SequencedSkill(Skill[P], abc.ABC):
    """A robot skill made of phases (:class:`skills.steps.Step`), run in order.

    Contract for a subclass (template method: the base owns ``initialise``,
    ``update`` and ``terminate``):

    - implement :meth:`plan`: read the inputs and return the phases for this
      attempt; it runs in ``initialise``, each time the node is entered, and must
      not command anything itself;
    - optionally override :meth:`on_robot_setup` to check the robot handles.

    ``update`` polls the current phase once per tick, starts the next when one is
    done, and fails with the phase's reason and message when one fails. On
    preemption (``terminate(INVALID)``) the running server goal is cancelled and the
    robot holds where it is.
    """

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        sealed = [m for m in ("initialise", "update", "terminate") if m in cls.__dict__]
        if sealed:
            raise TypeError(
                f"{cls.__name__} overrides {', '.join(sealed)}: a sequenced skill "
                "implements plan()"
            )

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot handles (a missing robot fails here, before any tick)."""
        self._robot = context.require_robot(self.name)
        self._steps: list[Step] = []
        self._index = 0
        self.on_robot_setup(self._robot)

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Check the handles this skill needs (override when needed)."""

    @property
    def robot(self) -> RobotHandles:
        """The robot handles (after setup)."""
        return self._robot

    @abc.abstractmethod
    def plan(self) -> Sequence[Step]:
        """The phases of this attempt, from the inputs as they are now."""

    @property
    def phase(self) -> str:
        """The running phase's name ("" before the first and after the last)."""
        if 0 <= self._index < len(self._steps):
            return self._steps[self._index].name
        return ""

    def initialise(self) -> None:
        """Plan the phases and start the first."""
        self._steps = list(self.plan())
        self._index = 0
        if self._steps:
            self._steps[0].start(self._robot, self.context.clock.now())

    def update(self) -> Status:
        """Poll the running phase; move on, succeed, or fail with its reason."""
        now = self.context.clock.now()
        while self._index < len(self._steps):
            step = self._steps[self._index]
            status = step.poll(self._robot, now)
            if status.failure is not None:
                return self.fail(status.failure, status.message, self._facts(step))
            if status.running:
                self.feedback_message = step.name
                return Status.RUNNING
            self._index += 1
            if self._index < len(self._steps):
                self._steps[self._index].start(self._robot, now)
                # A phase that only issued a command is polled on the next tick,
                # after the sim has advanced.
                self.feedback_message = self._steps[self._index].name
                return Status.RUNNING
        self.feedback_message = "done"
        return Status.SUCCESS

    def _facts(self, step: Step) -> dict[str, float | str]:
        """What the robot knows when a phase fails.

        The phase, and where its hand (the grasp point) is, from the joint
        encoders and the base odometry.
        """
        kin: Any = getattr(self._robot, "kinematics", None)
        if kin is None:  # a robot without a model (some tests' fakes)
            return {"phase": step.name}
        q = kin.configuration(dict(self._robot.hsr.joint_state().positions))
        hand = kin.frame_pose(GRASP_SITE, q)[:3, 3]
        return {
            "phase": step.name,
            "hand_x_m": round(float(hand[0]), 4),
            "hand_y_m": round(float(hand[1]), 4),
            "hand_z_m": round(float(hand[2]), 4),
        }

    def terminate(self, new_status: Status) -> None:
        """On preemption, cancel the server goal and hold the robot."""
        if new_status is Status.INVALID and 0 <= self._index < len(self._steps):
            self._robot.server.cancel()
            self._robot.hsr.hold()
        self._index = len(self._steps)
