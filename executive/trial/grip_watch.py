"""The robot's own grip check while it holds still for the referee.

A tree that grasps ends in success when the object is held; the referee then
holds the robot still for its hold check (:class:`executive.trial.judge.TrialJudge`)
and judges whether the object is still in the gripper. An object that leaves the
fingers in those seconds was a success the robot reported and the referee
refuted. A real robot holding an object goes on sensing its gripper: so does this
one. While the runner holds (:meth:`executive.runner.Runner.hold`), the
:class:`GripWatch` checks the gripper's opening and finger forces every control
period, as ``object_held`` does (:func:`skills.grip.grip_problem`), and a grip that
fails becomes the trial's ``slip`` failure: the robot reports the drop it sensed.

Only the opening and the finger forces are checked, not the narrowing since the
grip settled (``hold_steady``'s check): soft balls creep past a 3 mm narrowing
over seconds while held, and here no recovery could follow a false alarm.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from skills.failure import Failure, FailureReason
from skills.grip import grip_problem
from skills.object_held import ObjectHeldParams
from world.robot.hsr import HSR

__all__ = ("HOLD_NODE", "GripWatch")

#: The node path of a failure the watch reports (no tree node is running then).
HOLD_NODE = "after the tree/hold check"


@dataclass(slots=True)
class GripWatch:
    """Checks the grip while the robot holds still after its tree.

    Args:
        hsr: the robot (its gripper opening and finger contact forces).
        params: the thresholds, ``object_held``'s by default.

    Attributes:
        failure: the first failed check, or ``None`` while the grip holds.
        holding: whether the gripper held something when the watch began (the
            tree ended); a tree that ended with nothing in the hand (one that only
            plans) is not watched.
    """

    hsr: HSR
    params: ObjectHeldParams = field(default_factory=ObjectHeldParams)
    failure: Failure | None = None
    holding: bool = field(init=False)

    def __post_init__(self) -> None:
        """Note whether there is a grip to watch."""
        self.holding = self._problem() is None

    def _problem(self) -> str | None:
        p = self.params
        return grip_problem(
            self.hsr, min_width_m=p.min_width_m, min_contact_N=p.min_contact_N
        )

    def check(self) -> None:
        """Check the grip now (call once per control period of the hold)."""
        if self.failure is not None or not self.holding:
            return
        problem = self._problem()
        if problem is None:
            return
        self.failure = Failure(
            reason=FailureReason.SLIP,
            node=HOLD_NODE,
            sim_time_s=round(self.hsr.time_s, 3),
            message=f"after the tree, holding still: {problem}",
            facts={"phase": "hold check"},
        )
