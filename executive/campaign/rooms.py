"""The report's section on a room task's campaign (tidy-up, fetch): issue #18.

Per trial the referee's verdict in a room holds where every object started and
ended, how many of a tidy-up's objects were moved, and the base's contacts
(navigation collisions). :func:`room_lines` summarises them: the task's success
with its 95 % interval, objects moved, time, failures by reason (the robot's and
the referee's), navigation collisions, and one row per trial.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from executive.campaign.agreement import finished
from executive.campaign.results import TrialResult
from executive.trial.record import TrialRecord

__all__ = ("is_room_campaign", "room_lines")


def _rooms(results: Sequence[TrialResult]) -> list[TrialRecord]:
    return [r for r in finished(results) if r.referee.navigation_collisions is not None]


def is_room_campaign(results: Sequence[TrialResult]) -> bool:
    """Whether the trials ran in a room (their verdicts count the base's contacts)."""
    return bool(_rooms(results))


def room_lines(results: Sequence[TrialResult]) -> list[str]:
    """The report's section on a room task (nothing for the single-table tasks)."""
    from executive.campaign.report import wilson_interval

    records = _rooms(results)
    if not records:
        return []
    n = len(records)
    won = sum(r.referee.success for r in records)
    ci = wilson_interval(won, n)
    sim = np.array([r.sim_time_s for r in records])
    travel = np.array([r.base_travel_m for r in records])
    lines = [
        "## The room task",
        "",
        f"- Complete (the referee's criterion): **{won} / {n}** "
        f"({100.0 * won / n:.1f} %, 95 % interval {100.0 * ci.low:.1f}-"
        f"{100.0 * ci.high:.1f} %).",
    ]
    tidy = [r for r in records if r.referee.objects_to_move is not None]
    if tidy:
        moved = sum(r.referee.objects_moved or 0 for r in tidy)
        to_move = sum(r.referee.objects_to_move or 0 for r in tidy)
        spread = Counter(
            f"{r.referee.objects_moved}/{r.referee.objects_to_move}" for r in tidy
        )
        lines.append(
            f"- Objects moved: {moved} of {to_move} "
            f"({100.0 * moved / max(to_move, 1):.1f} %); per trial: "
            + ", ".join(f"{k}: {v}" for k, v in sorted(spread.items(), reverse=True))
            + "."
        )
        if moved:
            lines.append(
                f"- Sim time per object moved: {sim.sum() / moved:.1f} s "
                "(the drives, the looks, the pick-ups and the put-downs)."
            )
    bumped = [r for r in records if (r.referee.navigation_collisions or 0) > 0]
    worst = max((r.referee.max_base_contact_N or 0.0) for r in records)
    lines += [
        f"- Sim time per trial: mean {sim.mean():.1f} s, max {sim.max():.1f} s; "
        f"base travel: mean {travel.mean():.2f} m.",
        f"- Navigation collisions (the base touching anything, referee): "
        f"{sum(r.referee.navigation_collisions or 0 for r in records)} in "
        f"{len(bumped)} of {n} trials (largest force {worst:.1f} N).",
    ]
    robot = Counter(r.robot_reason or "reported success" for r in records)
    referee = Counter(r.referee_reason or "success" for r in records)
    lines += [
        "- The robot's outcome: "
        + ", ".join(f"{k} {v}" for k, v in robot.most_common())
        + "; the referee's: "
        + ", ".join(f"{k} {v}" for k, v in referee.most_common())
        + ".",
        "",
        "| trial | seed | referee | robot | objects moved | sim time [s] "
        "| base travel [m] | navigation collisions |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in records:
        moved_cell = (
            "-"
            if r.referee.objects_to_move is None
            else f"{r.referee.objects_moved}/{r.referee.objects_to_move}"
        )
        lines.append(
            f"| `{r.trial_id}` | {r.seed} | {r.referee_reason or 'success'} | "
            f"{r.robot_reason or 'success'} | {moved_cell} | {r.sim_time_s:.1f} | "
            f"{r.base_travel_m:.2f} | {r.referee.navigation_collisions} |"
        )
    lines.append("")
    return lines
