"""Campaign reports: the paper's Table 1 layout, intervals, reasons, plots.

:func:`write_report` reads ``DIR/trials.jsonl`` and writes ``DIR/report.md`` with
its provenance (:mod:`executive.campaign.provenance`), successes per object and
surface beside the reference numbers with what ten trials per cell can and cannot
tell apart, totals with Wilson 95% score intervals (``scipy.stats.binomtest``),
the sum over the cells of ``|ours - reference|``, the failure reasons per cell, how
often the robot knew what happened (grasp and collision agreement, kept apart:
:mod:`executive.campaign.agreement`), and three plots
(:mod:`executive.campaign.plots`).

A trial counts as a success when the *referee* (ground truth) says so, as in the
paper; the robot's own verdict is compared with it, not used for the table.
"""

from __future__ import annotations

import os
from collections import Counter, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from executive.campaign.agreement import (
    collision_agreement,
    finished,
    grasp_agreement,
)
from executive.campaign.compare import PairedComparison, compare_campaigns
from executive.campaign.planning import planning_lines
from executive.campaign.plots import (
    TableLayout,
    plot_difference,
    plot_paths,
    plot_success,
)
from executive.campaign.provenance import provenance_lines
from executive.campaign.recovery import recovery_lines
from executive.campaign.results import (
    RESULTS_FILE,
    TrialResult,
    read_results,
    read_results_checked,
    results_file,
)
from executive.campaign.rooms import is_room_campaign, room_lines
from executive.campaign.spec import CampaignSpec
from executive.trial.record import TrialError, TrialRecord

__all__ = (
    "CellStats",
    "Interval",
    "comparison_lines",
    "summarise",
    "wilson_interval",
    "write_report",
)

#: z for a two-sided 95% interval.
_Z95 = 1.959963984540054


@dataclass(frozen=True, slots=True, kw_only=True)
class Interval:
    """A proportion's confidence interval, both ends in [0, 1]."""

    low: float
    high: float


def wilson_interval(successes: int, trials: int, z: float = _Z95) -> Interval:
    """Wilson score interval for a binomial proportion (Wilson 1927).

    ``scipy.stats.binomtest(...).proportion_ci(method="wilson")``, without
    continuity correction, at the confidence level of ``z``.

    Args:
        successes: number of successes, ``0 <= successes <= trials``.
        trials: number of trials; 0 gives the uninformative ``[0, 1]``.
        z: the normal quantile (1.96 for 95%).

    Returns:
        The interval.

    Raises:
        ValueError: ``successes`` outside ``[0, trials]``.
    """
    if not 0 <= successes <= trials:
        raise ValueError(f"successes {successes} outside [0, {trials}]")
    if trials == 0:
        return Interval(low=0.0, high=1.0)
    from scipy.stats import binomtest, norm

    level = float(2.0 * norm.cdf(z) - 1.0)
    ci = binomtest(successes, trials).proportion_ci(
        confidence_level=level, method="wilson"
    )
    # At k = 0 and k = n the bounds are exactly 0 and 1; do not let rounding move them.
    low = 0.0 if successes == 0 else max(0.0, float(ci.low))
    high = 1.0 if successes == trials else min(1.0, float(ci.high))
    return Interval(low=low, high=high)


def cell_differs(ours: int, n_ours: int, ref: int, n_ref: int) -> float:
    """Two-sided p of Fisher's exact test: one cell's rate against the reference's.

    The two are independent samples (different robots, placements and days), so
    the test is on the 2x2 table of successes and failures (``scipy.stats``).
    """
    from scipy.stats import fisher_exact

    table = [[ours, n_ours - ours], [ref, n_ref - ref]]
    return float(fisher_exact(table).pvalue)


@dataclass(frozen=True, slots=True, kw_only=True)
class CellStats:
    """One (object, scene) cell of the table.

    Attributes:
        trials: finished trials (errors excluded).
        successes: referee-judged successes.
        errors: trials that crashed.
        robot_reasons: the robot's own failure reasons among failed trials.
        referee_reasons: the referee's reasons among failed trials.
    """

    trials: int
    successes: int
    errors: int
    robot_reasons: Mapping[str, int]
    referee_reasons: Mapping[str, int]


def summarise(results: Iterable[TrialResult]) -> dict[tuple[str, str], CellStats]:
    """Aggregate results per (object, scene).

    Args:
        results: trial records from ``trials.jsonl``.

    Returns:
        Cell statistics keyed by ``(object, scene)``.
    """
    groups: dict[tuple[str, str], list[TrialResult]] = defaultdict(list)
    for result in results:
        groups[(result.object, result.scene)].append(result)
    cells: dict[tuple[str, str], CellStats] = {}
    for key, group in groups.items():
        done = finished(group)
        failed = [r for r in done if not r.referee.success]
        cells[key] = CellStats(
            trials=len(done),
            successes=len(done) - len(failed),
            errors=len(group) - len(done),
            robot_reasons=Counter(r.robot_reason or "reported success" for r in failed),
            referee_reasons=Counter(r.referee_reason or "unknown" for r in failed),
        )
    return cells


def _fmt_interval(successes: int, trials: int) -> str:
    interval = wilson_interval(successes, trials)
    return f"[{interval.low:.2f}, {interval.high:.2f}]"


def _fmt_reasons(reasons: Mapping[str, int]) -> str:
    return ", ".join(f"{k} x{v}" for k, v in sorted(reasons.items())) or "-"


def comparison_lines(
    comparison: PairedComparison, *, label_a: str, label_b: str
) -> list[str]:
    """The report section of a paired comparison (Markdown lines).

    Args:
        comparison: from :func:`executive.campaign.compare.compare_campaigns`.
        label_a: how the section names campaign A (this one).
        label_b: how it names campaign B (the other).
    """
    total = comparison.total
    lines = [f"## Paired comparison: {label_a} against {label_b}", ""]
    lines.append(
        f"{total.pairs} trials on the same seeds. Successes (referee): {label_a} "
        f"{total.successes_a}, {label_b} {total.successes_b}. Discordant pairs: "
        f"{total.only_a} succeed only in {label_a}, {total.only_b} only in "
        f"{label_b}; exact McNemar test (two-sided binomial test on the "
        f"discordant pairs, scipy): p = {total.mcnemar_p():.3g}."
    )
    lines.append("")
    changed = [(k, c) for k, c in comparison.cells.items() if c.discordant]
    if changed:
        lines.append(
            f"| object | scene | {label_a} | {label_b} | only {label_a} "
            f"| only {label_b} | p |"
        )
        lines.append("| --- | --- | --- | --- | --- | --- | --- |")
        for (obj, scene), cell in changed:
            lines.append(
                f"| {obj} | {scene} | {cell.successes_a} / {cell.pairs} | "
                f"{cell.successes_b} / {cell.pairs} | {cell.only_a} | {cell.only_b} "
                f"| {cell.mcnemar_p():.3g} |"
            )
        lines.append("")
        lines.append(
            "Cells not listed had the same outcome in both campaigns on every seed. "
            "Per-cell p-values are for reading, not for a verdict: with ten pairs a "
            "cell needs at least six discordant pairs, all one way, to reach p < 0.05."
        )
    else:
        lines.append("Every pair had the same outcome in both campaigns.")
    for what, ids in (
        (f"only in {label_a} (or an error in {label_b})", comparison.unpaired_a),
        (f"only in {label_b} (or an error in {label_a})", comparison.unpaired_b),
        ("with different seeds (not compared)", comparison.seed_mismatches),
    ):
        if ids:
            lines.append("")
            lines.append(f"Trials {what}: {', '.join(f'`{i}`' for i in ids)}.")
    lines.append("")
    return lines


@dataclass(frozen=True, slots=True, kw_only=True)
class _Layout(TableLayout):
    """The table's layout and the report's title."""

    title: str


def _layout(
    spec: CampaignSpec | None, cells: Mapping[tuple[str, str], CellStats], name: str
) -> _Layout:
    return _Layout(
        title=spec.name if spec else name,
        objects=list(spec.objects) if spec else sorted({k[0] for k in cells}),
        scenes=list(spec.scenes) if spec else sorted({k[1] for k in cells}),
        reference=spec.reference if spec else {},
        ref_label=spec.reference_label if spec else "reference",
        ref_trials=spec.reference_trials if spec else 10,
    )


_EMPTY = CellStats(
    trials=0, successes=0, errors=0, robot_reasons={}, referee_reasons={}
)

#: A cell's rate differs from the reference's "beyond noise" below this p.
_CELL_ALPHA = 0.05


def _table_lines(cells: Mapping[tuple[str, str], CellStats], lay: _Layout) -> list[str]:
    """The Table-1 layout with totals, the cell-level noise note and the distance."""
    lines: list[str] = []
    header = ["object"]
    for scene in lay.scenes:
        header += [f"{scene} (ours)", f"{scene} ({lay.ref_label})"]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + " --- |" * len(header))
    totals = {s: [0, 0, 0] for s in lay.scenes}  # ours successes, ours trials, ref
    distance, compared, beyond = 0, 0, []
    for obj in lay.objects:
        row = [obj]
        for scene in lay.scenes:
            cell = cells.get((obj, scene), _EMPTY)
            ref = lay.reference.get(obj, {}).get(scene)
            err = f" ({cell.errors} err)" if cell.errors else ""
            mark = ""
            if ref is not None and cell.trials:
                distance += abs(cell.successes - ref)
                compared += 1
                p = cell_differs(cell.successes, cell.trials, ref, lay.ref_trials)
                if p < _CELL_ALPHA:
                    mark = " *"
                    beyond.append(f"{obj} on {scene} (p = {p:.2g})")
            row.append(f"{cell.successes} / {cell.trials}{err}{mark}")
            row.append("-" if ref is None else f"{ref} / {lay.ref_trials}")
            totals[scene][0] += cell.successes
            totals[scene][1] += cell.trials
            totals[scene][2] += 0 if ref is None else ref
        lines.append("| " + " | ".join(row) + " |")
    total_row = ["**total**"]
    for scene in lay.scenes:
        s, n, r = totals[scene]
        total_row.append(f"**{s} / {n}** {_fmt_interval(s, n)}")
        n_ref = lay.ref_trials * sum(
            1 for o in lay.objects if scene in lay.reference.get(o, {})
        )
        total_row.append(
            f"**{r} / {n_ref}** {_fmt_interval(r, n_ref)}" if n_ref else "-"
        )
    lines.append("| " + " | ".join(total_row) + " |")
    lines.append("")
    lines.append("Brackets: Wilson 95% score intervals of the success rate.")
    lines.append("")
    n_cell = max((c.trials for c in cells.values()), default=0)
    if n_cell:
        half = wilson_interval(n_cell // 2, n_cell)
        lines.append(
            f"**Uncertainty per cell.** A cell holds {n_cell} trials: its 95% "
            f"interval is wide (at {n_cell // 2} / {n_cell}: [{half.low:.2f}, "
            f"{half.high:.2f}]), so single cells differ by chance by several "
            "successes; read the totals and the pattern, not one cell."
        )
    if compared:
        lines.append(
            f"Cells marked * differ from the {lay.ref_label}'s beyond that noise "
            f"(Fisher's exact test of the two cells' counts, p < {_CELL_ALPHA}, not "
            f"corrected for the {compared} tests): "
            + (", ".join(beyond) if beyond else "none")
            + "."
        )
        lines.append("")
        lines.append(
            f"**Distance from the {lay.ref_label}:** the sum over the {compared} "
            f"cells of |ours - {lay.ref_label}| is **{distance}** successes."
        )
    lines.append("")
    return lines


def _reason_lines(
    cells: Mapping[tuple[str, str], CellStats], lay: _Layout
) -> list[str]:
    lines = ["## Failure reasons per cell", ""]
    lines.append("| object | scene | failed | robot's reasons | referee's reasons |")
    lines.append("| --- | --- | --- | --- | --- |")
    for obj in lay.objects:
        for scene in lay.scenes:
            cell = cells.get((obj, scene), _EMPTY)
            failed = cell.trials - cell.successes
            if failed == 0 and cell.errors == 0:
                continue
            lines.append(
                f"| {obj} | {scene} | {failed} | {_fmt_reasons(cell.robot_reasons)} "
                f"| {_fmt_reasons(cell.referee_reasons)} |"
            )
    lines.append("")
    return lines


def _agreement_lines(results: Sequence[TrialResult]) -> list[str]:
    lines = ["## Does the robot know when it failed?", ""]
    agree = grasp_agreement(results)
    lines.append("### Grasp outcome")
    lines.append("")
    if agree.trials:
        lines.append(
            f"- Outcome (robot's status vs referee's verdict) agreed in "
            f"{agree.outcome_agree} / {agree.trials} trials "
            f"{_fmt_interval(agree.outcome_agree, agree.trials)}."
        )
    if agree.both_failed:
        lines.append(
            f"- Where both say failure, the robot's reason meant the referee's outcome "
            f"in {agree.reason_agree} / {agree.both_failed} trials (a failure "
            "before the object was held, such as not_detected or missed_grasp, means "
            "not_grasped)."
        )
    lines.append("")
    lines.append("| robot says | referee says | trials |")
    lines.append("| --- | --- | --- |")
    for (robot, ref), count in sorted(agree.confusion.items()):
        lines.append(f"| {robot} | {ref} | {count} |")
    lines.append("")
    hits = collision_agreement(results)
    lines.append("### Collisions: the safety stop against the referee")
    lines.append("")
    lines.append(
        "The robot's safety stop reads what the real HSR senses (wrist force-torque "
        "sensor, joint efforts, base bumper); the referee judges a strong collision "
        "from MuJoCo's contact forces between the robot and the furniture. Neither "
        "reads the other."
    )
    lines.append("")
    lines.append("| | referee: strong collision | referee: none |")
    lines.append("| --- | --- | --- |")
    lines.append(
        f"| robot stopped | {hits.agreed} | {hits.false_stops} without a strong "
        f"collision ({hits.false_light} on a lighter touch of the furniture, "
        f"{hits.false_none} without robot-furniture contact) |"
    )
    lines.append(
        f"| robot did not stop | {hits.missed} missed stops | "
        f"{hits.trials - hits.agreed - hits.false_stops - hits.missed} |"
    )
    lines.append("")
    lines.append(
        "A stop on a lighter touch stopped a real contact before it grew strong; a "
        "stop without robot-furniture contact is false for the table but may be real "
        "otherwise: the robot pushing the object, or an object falling on the base, "
        "is not a collision for the referee (the paper's criterion is the table)."
    )
    lines.append("")
    if hits.missed_ids:
        lines.append(
            "Missed stops: " + ", ".join(f"`{i}`" for i in hits.missed_ids) + "."
        )
        lines.append("")
    return lines


def _time_lines(results: Sequence[TrialResult]) -> list[str]:
    timed = [r for r in finished(results) if r.wall_time_s > 0.0]
    if not timed:
        return []
    sim = np.array([r.sim_time_s for r in timed])
    wall = np.array([r.wall_time_s for r in timed])
    travel = np.array([r.base_travel_m for r in timed])
    whole_body = sum(1 for r in timed if r.paths.min_m_cap < 1.0)
    return [
        "## Time and motion",
        "",
        f"- Sim time per trial: mean {sim.mean():.1f} s (max {sim.max():.1f} s); "
        f"wall time per trial in its worker: mean {wall.mean():.2f} s "
        f"(max {wall.max():.2f} s): {sim.sum() / wall.sum():.1f}x faster than "
        "real time.",
        f"- Base travel (alignment, whole-body motion, retreat): mean "
        f"{travel.mean():.3f} m. Whole-body motion (m_cap < 1, the base joining "
        f"the arm) happened in {whole_body} / {len(timed)} trials; the others "
        "were reached by the arm alone after alignment.",
        "",
    ]


def _lost_lines(results: Sequence[TrialResult], out_dir: Path) -> list[str]:
    lines: list[str] = []
    errors = [r for r in results if isinstance(r, TrialError)]
    if errors:
        lines += ["## Errors", ""]
        for error in errors:
            lines.append(f"- `{error.trial_id}`: {error.error_type}: {error.message}")
        lines.append("")
    lost = [r for r in finished(results) if not r.referee.success]
    if lost:
        lines.append("## Failed trials, and how to replay them")
        lines.append("")
        lines.append(
            "Each runs again from its record (`lucy replay` checks the new record "
            "equals the stored one); add `--rrd F.rrd` or `--mp4 F.mp4` to see it."
        )
        lines.append("")
        lines.append("| trial | seed | robot | referee | replay |")
        lines.append("| --- | --- | --- | --- | --- |")
        for record in lost:
            command = f"lucy replay {out_dir} {record.trial_id}"
            recording = (
                f" ([.rrd]({os.path.relpath(record.rrd, out_dir)}))"
                if record.rrd
                else ""
            )
            lines.append(
                f"| `{record.trial_id}`{recording} | {record.seed} | "
                f"{record.robot_reason or 'reported success'} | "
                f"{record.referee_reason} | `{command}` |"
            )
        lines.append("")
    return lines


def write_report(
    out_dir: str | Path,
    spec: CampaignSpec | None = None,
    *,
    plots: bool = True,
    against: str | Path | None = None,
) -> Path:
    """Write ``report.md`` (and PNG plots) for a campaign directory.

    Args:
        out_dir: the campaign directory holding ``trials.jsonl``.
        spec: the campaign (for the order of rows and the reference numbers);
            without it the rows come from the results.
        plots: also write the heatmaps and ``paths.png``.
        against: another campaign directory on the same seeds: adds the paired
            comparison (:mod:`executive.campaign.compare`).

    Returns:
        The path of ``report.md``.
    """
    out_dir = Path(out_dir)
    read = read_results_checked(results_file(out_dir) or out_dir / RESULTS_FILE)
    results = list(read.records)
    cells = summarise(results)
    lay = _layout(spec, cells, out_dir.name)

    lines = [f"# Campaign report: {lay.title}", ""]
    if is_room_campaign(results):
        lines.append(
            f"{len(results)} trial records; success is judged by the referee (ground "
            "truth: where each object rests at the end, by the task's criterion; "
            "no strong collision; the base touched nothing)."
        )
    else:
        lines.append(
            f"{len(results)} trial records; success is judged by the referee "
            "(ground truth: the object is held after the retreat and the robot did "
            "not hit the table hard), as in the paper."
        )
    if read.damaged:
        lines.append(
            f"{len(read.damaged)} damaged line(s) of {RESULTS_FILE} skipped (line "
            f"{', '.join(map(str, read.damaged))}); `lucy campaign` runs their "
            "trials again."
        )
    lines.append("")
    lines += _table_lines(cells, lay)
    lines += room_lines(results)
    lines += provenance_lines(out_dir, finished(results))
    lines += _reason_lines(cells, lay)
    lines += _agreement_lines(results)
    lines += planning_lines(results)
    lines += recovery_lines(results)
    lines += _time_lines(results)
    lines += _lost_lines(results, out_dir)
    if against is not None:
        other = Path(against)
        other_results = read_results(results_file(other) or other / RESULTS_FILE)
        comparison = compare_campaigns(results, other_results)
        lines += comparison_lines(comparison, label_a=lay.title, label_b=other.name)
    if plots and results:
        lines += _plot_lines(out_dir, cells, lay, finished(results))
    report = out_dir / "report.md"
    report.write_text("\n".join(lines), encoding="utf-8")
    return report


def _plot_lines(
    out_dir: Path,
    cells: Mapping[tuple[str, str], CellStats],
    lay: _Layout,
    records: Sequence[TrialRecord],
) -> list[str]:
    lines = ["## Plots", ""]
    lines.append(f"![success heatmap]({plot_success(out_dir, cells, lay).name})")
    difference = plot_difference(out_dir, cells, lay)
    if difference is not None:
        lines += ["", f"![ours minus {lay.ref_label}]({difference.name})"]
    paths = plot_paths(out_dir, records)
    if paths is not None:
        lines += ["", f"![planned vs executed]({paths.name})"]
    lines.append("")
    return lines
