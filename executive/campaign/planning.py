"""How well ``plan_grasp`` predicted what happened, over a campaign.

Each trial record of a tree with ``plan_grasp`` holds its plan (``grasp_plan``): the
chosen approach and the failure predicted for it (``None``: predicted feasible).
A trial where ``plan_grasp`` itself failed predicted a failure and never moved
(with ``enforce: true``): what would have happened is not known, so those trials
are counted apart. Where the plan ran, its prediction is compared with the
referee's verdict: a predicted failure that failed is a true positive; precision
is the share of predicted failures that failed, recall the share of failures that
were predicted.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from executive.campaign.agreement import finished
from executive.campaign.results import TrialResult

__all__ = ("PlanningStats", "format_share", "planning_lines", "planning_stats")

_PLANNER = "plan_grasp"


@dataclass(frozen=True, slots=True, kw_only=True)
class PlanningStats:
    """Predictions against outcomes.

    Attributes:
        planned: trials with a plan or a planning failure.
        approaches: how often each approach was chosen.
        refused: trials ``plan_grasp`` ended before moving (predicted failures
            not run), by reason.
        true_positive: predicted failure, failed.
        false_positive: predicted failure, succeeded.
        false_negative: predicted feasible, failed.
        true_negative: predicted feasible, succeeded.
    """

    planned: int
    approaches: Counter[str]
    refused: Counter[str]
    true_positive: int
    false_positive: int
    false_negative: int
    true_negative: int

    @property
    def precision(self) -> float | None:
        """Share of the predicted failures that failed (``None``: none predicted)."""
        predicted = self.true_positive + self.false_positive
        return None if predicted == 0 else self.true_positive / predicted

    @property
    def recall(self) -> float | None:
        """Share of the failures that were predicted (``None``: none failed)."""
        failed = self.true_positive + self.false_negative
        return None if failed == 0 else self.true_positive / failed


def planning_stats(results: Sequence[TrialResult]) -> PlanningStats | None:
    """Predictions against outcomes, or ``None`` when no trial planned."""
    approaches: Counter[str] = Counter()
    refused: Counter[str] = Counter()
    tp = fp = fn = tn = planned = 0
    for record in finished(results):
        failure = record.failure
        if failure is not None and failure.node.endswith(_PLANNER):
            planned += 1
            refused[str(failure.reason)] += 1
            continue
        plan = record.grasp_plan
        if plan is None:
            continue
        planned += 1
        approaches[str(plan.get("approach"))] += 1
        predicted_failure = plan.get("predicted_failure") is not None
        failed = not record.referee.success
        if predicted_failure and failed:
            tp += 1
        elif predicted_failure:
            fp += 1
        elif failed:
            fn += 1
        else:
            tn += 1
    if planned == 0:
        return None
    return PlanningStats(
        planned=planned,
        approaches=approaches,
        refused=refused,
        true_positive=tp,
        false_positive=fp,
        false_negative=fn,
        true_negative=tn,
    )


def format_share(value: float | None) -> str:
    """A precision or recall with two decimals, ``-`` when undefined."""
    return "-" if value is None else f"{value:.2f}"


def planning_lines(results: Sequence[TrialResult]) -> list[str]:
    """The report's section on grasp planning (nothing without planning)."""
    stats = planning_stats(results)
    if stats is None:
        return []
    chosen = ", ".join(f"{a} x{n}" for a, n in stats.approaches.most_common()) or "-"
    refused = ", ".join(f"{r} x{n}" for r, n in stats.refused.most_common()) or "none"
    return [
        "## Grasp planning: predicted before moving, against what happened",
        "",
        f"- {stats.planned} trials planned; approaches run: {chosen}.",
        f"- Ended by the planner before moving (predicted failures, not run): "
        f"{refused}.",
        "",
        "| plan run | referee: failure | referee: success |",
        "| --- | --- | --- |",
        f"| predicted to fail | {stats.true_positive} | {stats.false_positive} |",
        f"| predicted feasible | {stats.false_negative} | {stats.true_negative} |",
        "",
        f"Precision of the predicted failures {format_share(stats.precision)}, "
        f"recall {format_share(stats.recall)} (over the plans that ran; a plan "
        "predicted to fail runs only with `enforce: false`).",
        "",
    ]
