"""Does the robot know what happened? Its own verdicts against the referee's.

Two questions, kept apart because they fail differently:

* **Grasp agreement** (:func:`grasp_agreement`): did the robot's status (success or
  failure) match the referee's verdict, and where both say failure, did the
  robot's reason mean the referee's outcome?
* **Collision agreement** (:func:`collision_agreement`): the robot's safety stop
  reads only what the real HSR senses (wrist force-torque sensor, joint efforts,
  base bumper; :mod:`world.wholebody.safety`), the referee reads MuJoCo's contact
  forces between the robot and the furniture. A *false stop* is a safety stop
  without a strong collision (split into stops on a lighter touch of the
  furniture and stops with no robot-furniture contact at all, such as a held
  object pressed on the table); a *missed stop* is a strong collision the robot
  did not stop for.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass

from executive.campaign.results import TrialResult
from executive.trial.judge import outcome_class
from executive.trial.record import TrialRecord
from skills.failure import FailureReason

__all__ = (
    "CollisionAgreement",
    "GraspAgreement",
    "collision_agreement",
    "finished",
    "grasp_agreement",
    "stopped",
)


def finished(results: Iterable[TrialResult]) -> list[TrialRecord]:
    """The trials that ran to a verdict (errors left out)."""
    return [r for r in results if isinstance(r, TrialRecord)]


@dataclass(frozen=True, slots=True, kw_only=True)
class GraspAgreement:
    """The robot's status and reasons against the referee's.

    Attributes:
        trials: finished trials.
        outcome_agree: trials whose status matched the verdict.
        both_failed: trials both call a failure.
        reason_agree: of those, the robot's reason meant the referee's outcome.
        confusion: (robot's reason or ``success``, referee's) -> trials.
    """

    trials: int
    outcome_agree: int
    both_failed: int
    reason_agree: int
    confusion: Counter[tuple[str, str]]


def grasp_agreement(results: Iterable[TrialResult]) -> GraspAgreement:
    """Compare the robot's outcomes and reasons with the referee's."""
    done = finished(results)
    both_failed = [r for r in done if not r.succeeded and not r.referee.success]
    # The robot's reasons are finer than the referee's physical outcomes; compare
    # the outcome each robot reason means (executive.trial.judge.outcome_class).
    return GraspAgreement(
        trials=len(done),
        outcome_agree=sum(r.succeeded == r.referee.success for r in done),
        both_failed=len(both_failed),
        reason_agree=sum(
            outcome_class(r.robot_reason) == r.referee_reason for r in both_failed
        ),
        confusion=Counter(
            (r.robot_reason or "success", r.referee_reason or "success") for r in done
        ),
    )


def stopped(record: TrialRecord) -> bool:
    """Whether the robot's safety stop ended a motion in the trial."""
    return any(f.reason is FailureReason.COLLISION for f in record.failures_seen)


@dataclass(frozen=True, slots=True, kw_only=True)
class CollisionAgreement:
    """The robot's safety stops against the referee's strong collisions.

    Attributes:
        trials: finished trials.
        stops: trials with a safety stop.
        strong: trials the referee judged a strong collision.
        agreed: a stop and a strong collision.
        false_light: a stop after a robot-furniture touch below the strong line.
        false_none: a stop with no robot-furniture contact at all.
        missed: a strong collision without a stop.
        missed_ids: the missed trials' ids.
        false_ids: the false stops' ids.
    """

    trials: int
    stops: int
    strong: int
    agreed: int
    false_light: int
    false_none: int
    missed: int
    missed_ids: tuple[str, ...]
    false_ids: tuple[str, ...]

    @property
    def false_stops(self) -> int:
        """Safety stops without a strong collision."""
        return self.false_light + self.false_none


def collision_agreement(results: Iterable[TrialResult]) -> CollisionAgreement:
    """Count agreed, false and missed safety stops."""
    done = finished(results)
    agreed = false_light = false_none = 0
    missed: list[str] = []
    false: list[str] = []
    for record in done:
        strong = record.referee.reason == "collision"
        stop = stopped(record)
        if stop and strong:
            agreed += 1
        elif stop:
            false.append(record.trial_id)
            if record.referee.max_table_force_N > 0.0:
                false_light += 1
            else:
                false_none += 1
        elif strong:
            missed.append(record.trial_id)
    return CollisionAgreement(
        trials=len(done),
        stops=sum(stopped(r) for r in done),
        strong=sum(r.referee.reason == "collision" for r in done),
        agreed=agreed,
        false_light=false_light,
        false_none=false_none,
        missed=len(missed),
        missed_ids=tuple(missed),
        false_ids=tuple(false),
    )
