"""What the recoveries did over a campaign: per failure reason, seen and recovered.

A trial record of a tree with ``recover`` nodes holds every recovery that ran
(``recoveries``: the failure it answered, the branch, sim times, the outcome) and
every typed failure seen (``failures_seen``). Per reason this counts the failures
seen, the recoveries that answered one, those that helped (the branch succeeded)
and the sim time spent in them; per trial it counts the attempts (1 + recoveries)
of the trials the referee judged successful, and the false successes (the robot
reported success, the referee judged failure), which a recovering robot must not
have.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

from executive.campaign.agreement import finished
from executive.campaign.results import TrialResult

__all__ = ("ReasonRecovery", "RecoveryStats", "recovery_lines", "recovery_stats")


@dataclass(slots=True)
class ReasonRecovery:
    """One failure reason over a campaign.

    Attributes:
        seen: failures of this reason seen (recovered or not).
        answered: recoveries that answered one.
        helped: of those, recoveries whose branch succeeded.
        time_s: sim time spent in those recoveries [s].
        final: trials whose run failed with this reason in the end.
    """

    seen: int = 0
    answered: int = 0
    helped: int = 0
    time_s: float = 0.0
    final: int = 0


@dataclass(frozen=True, slots=True, kw_only=True)
class RecoveryStats:
    """The recoveries of one campaign.

    Attributes:
        trials: finished trials.
        with_recovery: trials in which at least one recovery ran.
        recovered: of those, trials the referee judged successful.
        successes: trials the referee judged successful.
        attempts: attempts (1 + recoveries) of each successful trial.
        false_successes: trial ids the robot called a success and the referee
            did not.
        by_reason: per failure reason.
        branches: how often each branch ran, and how often it helped.
    """

    trials: int
    with_recovery: int
    recovered: int
    successes: int
    attempts: tuple[int, ...]
    false_successes: tuple[str, ...]
    by_reason: dict[str, ReasonRecovery] = field(default_factory=dict)
    branches: dict[str, tuple[int, int]] = field(default_factory=dict)

    @property
    def attempts_per_success(self) -> float | None:
        """Mean attempts of a successful trial (``None``: no success)."""
        return sum(self.attempts) / len(self.attempts) if self.attempts else None

    @property
    def time_recovering_s(self) -> float:
        """Sim time spent in recoveries over the campaign [s]."""
        return sum(r.time_s for r in self.by_reason.values())


def recovery_stats(results: Sequence[TrialResult]) -> RecoveryStats | None:
    """The campaign's recoveries, or ``None`` when no trial ran one.

    A tree with ``recover`` nodes that never needed one gives ``None`` too: the
    records do not say which nodes a tree had.
    """
    records = list(finished(results))
    if not any(r.recoveries for r in records):
        return None
    by_reason: dict[str, ReasonRecovery] = {}
    branches: Counter[str] = Counter()
    helped_branches: Counter[str] = Counter()
    attempts: list[int] = []
    false: list[str] = []
    with_recovery = recovered = successes = 0
    for record in records:
        for failure in record.failures_seen:
            by_reason.setdefault(failure.reason.value, ReasonRecovery()).seen += 1
        for attempt in record.recoveries:
            entry = by_reason.setdefault(attempt.reason.value, ReasonRecovery())
            entry.answered += 1
            entry.time_s += attempt.duration_s
            name = attempt.branch.rsplit("/", 1)[-1]
            branches[name] += 1
            if attempt.outcome == "helped":
                entry.helped += 1
                helped_branches[name] += 1
        if record.failure is not None and not record.succeeded:
            reason = record.failure.reason.value
            by_reason.setdefault(reason, ReasonRecovery()).final += 1
        success = record.referee.success
        if record.recoveries:
            with_recovery += 1
            recovered += int(success)
        if success:
            successes += 1
            attempts.append(1 + len(record.recoveries))
        if record.succeeded and not success:
            false.append(record.trial_id)
    return RecoveryStats(
        trials=len(records),
        with_recovery=with_recovery,
        recovered=recovered,
        successes=successes,
        attempts=tuple(attempts),
        false_successes=tuple(false),
        by_reason=dict(sorted(by_reason.items(), key=lambda kv: -kv[1].seen)),
        branches={b: (n, helped_branches[b]) for b, n in branches.most_common()},
    )


def recovery_lines(results: Sequence[TrialResult]) -> list[str]:
    """The report's section on recoveries (nothing when none ran)."""
    stats = recovery_stats(results)
    if stats is None:
        return []
    per = stats.attempts_per_success
    lines = [
        "## Recovery by failure reason",
        "",
        f"- {stats.with_recovery} of {stats.trials} trials ran at least one "
        f"recovery; {stats.recovered} of them ended in success (referee).",
        f"- Attempts per success: {'-' if per is None else f'{per:.2f}'} "
        f"(1 = no recovery needed) over {stats.successes} successes; "
        f"{stats.time_recovering_s:.0f} s of sim time spent recovering.",
        f"- False successes (the robot reported success, the referee judged "
        f"failure): {len(stats.false_successes)}"
        + (f" ({', '.join(stats.false_successes)})" if stats.false_successes else "")
        + ".",
        "",
        "| failure reason | seen | recoveries run | helped | sim time recovering [s] "
        "| trials failed with it in the end |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for reason, r in stats.by_reason.items():
        lines.append(
            f"| {reason} | {r.seen} | {r.answered} | {r.helped} | {r.time_s:.0f} "
            f"| {r.final} |"
        )
    lines += [
        "",
        "Branches run (helped): "
        + ", ".join(f"{b} {n} ({h})" for b, (n, h) in stats.branches.items())
        + ".",
        "",
    ]
    return lines
