"""Campaign reports: the paper's Table 1 layout, intervals, reasons, plots.

:func:`write_report` reads ``DIR/trials.jsonl`` and writes ``DIR/report.md`` with
successes per object and surface beside the reference numbers, totals with Wilson
95% score intervals, the failure reasons per cell, how often the robot's own
failure reason agreed with the referee's, and two plots: a success heatmap and
planned-versus-executed grasp-point paths (like the paper's Fig. 6).

A trial counts as a success when the *referee* (ground truth) says so, as in the
paper; the robot's own verdict is compared with it, not used for the table.
"""

from __future__ import annotations

import math
import os
from collections import Counter, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from executive.campaign.compare import PairedComparison, compare_campaigns
from executive.campaign.results import (
    RESULTS_FILE,
    TrialResult,
    read_results,
    read_results_checked,
    results_file,
)
from executive.campaign.spec import CampaignSpec
from executive.trial.judge import outcome_class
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
    r"""Wilson score interval for a binomial proportion (Wilson 1927).

    .. math::
        \frac{\hat p + \frac{z^2}{2n} \pm z \sqrt{\frac{\hat p(1-\hat p)}{n}
        + \frac{z^2}{4n^2}}}{1 + \frac{z^2}{n}}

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
    p = successes / trials
    denom = 1.0 + z * z / trials
    centre = p + z * z / (2 * trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials))
    # At k = 0 and k = n the bounds are exactly 0 and 1; do not let rounding move them.
    low = 0.0 if successes == 0 else max(0.0, (centre - half) / denom)
    high = 1.0 if successes == trials else min(1.0, (centre + half) / denom)
    return Interval(low=low, high=high)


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


def _done(results: Iterable[TrialResult]) -> list[TrialRecord]:
    return [r for r in results if isinstance(r, TrialRecord)]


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
        done = _done(group)
        failed = [r for r in done if not r.referee.success]
        cells[key] = CellStats(
            trials=len(done),
            successes=len(done) - len(failed),
            errors=len(group) - len(done),
            robot_reasons=Counter(r.robot_reason or "reported success" for r in failed),
            referee_reasons=Counter(r.referee_reason or "unknown" for r in failed),
        )
    return cells


def _agreement(results: Sequence[TrialResult]) -> dict[str, Any]:
    done = _done(results)
    outcome_agree = sum(r.succeeded == r.referee.success for r in done)
    both_failed = [r for r in done if not r.succeeded and not r.referee.success]
    # The robot's reasons are finer than the referee's physical outcomes; compare
    # the outcome each robot reason means (executive.trial.judge.outcome_class).
    reason_agree = sum(
        outcome_class(r.robot_reason) == r.referee_reason for r in both_failed
    )
    confusion: Counter[tuple[str, str]] = Counter(
        (r.robot_reason or "success", r.referee_reason or "success") for r in done
    )
    return {
        "trials": len(done),
        "outcome_agree": outcome_agree,
        "both_failed": len(both_failed),
        "reason_agree": reason_agree,
        "confusion": confusion,
    }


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
        plots: also write ``success_heatmap.png`` and ``paths.png``.
        against: another campaign directory on the same seeds: adds the paired
            comparison (:mod:`executive.campaign.compare`).

    Returns:
        The path of ``report.md``.
    """
    out_dir = Path(out_dir)
    read = read_results_checked(results_file(out_dir) or out_dir / RESULTS_FILE)
    results = list(read.records)
    cells = summarise(results)
    objects = list(spec.objects) if spec else sorted({k[0] for k in cells})
    scenes = list(spec.scenes) if spec else sorted({k[1] for k in cells})
    reference = spec.reference if spec else {}
    ref_label = spec.reference_label if spec else "reference"
    ref_trials = spec.reference_trials if spec else 10
    title = spec.name if spec else out_dir.name
    empty = CellStats(
        trials=0, successes=0, errors=0, robot_reasons={}, referee_reasons={}
    )

    lines = [f"# Campaign report: {title}", ""]
    lines.append(
        f"{len(results)} trial records; success is judged by the referee (ground "
        "truth: the object is held after the retreat and the robot did not hit the "
        "table hard), as in the paper."
    )
    if read.damaged:
        lines.append(
            f"{len(read.damaged)} damaged line(s) of {RESULTS_FILE} skipped (line "
            f"{', '.join(map(str, read.damaged))}); `lucy campaign` runs their "
            "trials again."
        )
    lines.append("")
    header = ["object"]
    for scene in scenes:
        header += [f"{scene} (ours)", f"{scene} ({ref_label})"]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + " --- |" * len(header))
    totals = {s: [0, 0, 0] for s in scenes}  # ours successes, ours trials, ref
    for obj in objects:
        row = [obj]
        for scene in scenes:
            cell = cells.get((obj, scene), empty)
            ref = reference.get(obj, {}).get(scene)
            err = f" ({cell.errors} err)" if cell.errors else ""
            row.append(f"{cell.successes} / {cell.trials}{err}")
            row.append("-" if ref is None else f"{ref} / {ref_trials}")
            totals[scene][0] += cell.successes
            totals[scene][1] += cell.trials
            totals[scene][2] += 0 if ref is None else ref
        lines.append("| " + " | ".join(row) + " |")
    total_row = ["**total**"]
    for scene in scenes:
        s, n, r = totals[scene]
        total_row.append(f"**{s} / {n}** {_fmt_interval(s, n)}")
        n_ref = ref_trials * sum(1 for o in objects if scene in reference.get(o, {}))
        total_row.append(
            f"**{r} / {n_ref}** {_fmt_interval(r, n_ref)}" if n_ref else "-"
        )
    lines.append("| " + " | ".join(total_row) + " |")
    lines.append("")
    lines.append("Brackets: Wilson 95% score intervals of the success rate.")
    lines.append("")

    lines.append("## Failure reasons per cell")
    lines.append("")
    lines.append("| object | scene | failed | robot's reasons | referee's reasons |")
    lines.append("| --- | --- | --- | --- | --- |")
    for obj in objects:
        for scene in scenes:
            cell = cells.get((obj, scene), empty)
            failed = cell.trials - cell.successes
            if failed == 0 and cell.errors == 0:
                continue
            lines.append(
                f"| {obj} | {scene} | {failed} | {_fmt_reasons(cell.robot_reasons)} "
                f"| {_fmt_reasons(cell.referee_reasons)} |"
            )
    lines.append("")

    agree = _agreement(results)
    lines.append("## Does the robot know when it failed?")
    lines.append("")
    n = agree["trials"]
    if n:
        lines.append(
            f"- Outcome (robot's status vs referee's verdict) agreed in "
            f"{agree['outcome_agree']} / {n} trials "
            f"{_fmt_interval(agree['outcome_agree'], n)}."
        )
    if agree["both_failed"]:
        lines.append(
            f"- Where both say failure, the robot's reason meant the referee's outcome "
            f"in {agree['reason_agree']} / {agree['both_failed']} trials (a failure "
            "before the object was held, such as not_detected or missed_grasp, means "
            "not_grasped)."
        )
    lines.append("")
    lines.append("| robot says | referee says | trials |")
    lines.append("| --- | --- | --- |")
    for (robot, ref), count in sorted(agree["confusion"].items()):
        lines.append(f"| {robot} | {ref} | {count} |")
    lines.append("")

    timed = [r for r in _done(results) if r.wall_time_s > 0.0]
    if timed:
        sim = np.array([r.sim_time_s for r in timed])
        wall = np.array([r.wall_time_s for r in timed])
        travel = np.array([r.base_travel_m for r in timed])
        lines.append("## Time and motion")
        lines.append("")
        lines.append(
            f"- Sim time per trial: mean {sim.mean():.1f} s (max {sim.max():.1f} s); "
            f"wall time per trial in its worker: mean {wall.mean():.2f} s "
            f"(max {wall.max():.2f} s): {sim.sum() / wall.sum():.1f}x faster than "
            "real time."
        )
        whole_body = sum(1 for r in timed if r.paths.min_m_cap < 1.0)
        lines.append(
            f"- Base travel (alignment, whole-body motion, retreat): mean "
            f"{travel.mean():.3f} m. Whole-body motion (m_cap < 1, the base joining "
            f"the arm) happened in {whole_body} / {len(timed)} trials; the others "
            "were reached by the arm alone after alignment."
        )
        lines.append("")

    errors = [r for r in results if isinstance(r, TrialError)]
    if errors:
        lines.append("## Errors")
        lines.append("")
        for error in errors:
            lines.append(f"- `{error.trial_id}`: {error.error_type}: {error.message}")
        lines.append("")

    lost = [r for r in _done(results) if not r.referee.success]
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

    if against is not None:
        other = Path(against)
        other_results = read_results(results_file(other) or other / RESULTS_FILE)
        comparison = compare_campaigns(results, other_results)
        lines += comparison_lines(comparison, label_a=title, label_b=other.name)

    if plots and results:
        heatmap = _plot_heatmap(
            out_dir,
            cells=cells,
            objects=objects,
            scenes=scenes,
            reference=reference,
            ref_trials=ref_trials,
        )
        paths = _plot_paths(out_dir, results)
        lines.append("## Plots")
        lines.append("")
        lines.append(f"![success heatmap]({heatmap.name})")
        if paths is not None:
            lines.append("")
            lines.append(f"![planned vs executed]({paths.name})")
        lines.append("")

    report = out_dir / "report.md"
    report.write_text("\n".join(lines), encoding="utf-8")
    return report


def _plot_heatmap(
    out_dir: Path,
    *,
    cells: Mapping[tuple[str, str], CellStats],
    objects: Sequence[str],
    scenes: Sequence[str],
    reference: Mapping[str, Mapping[str, int]],
    ref_trials: int,
) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = [*scenes, *(f"{s}\n(ref)" for s in scenes)] if reference else list(scenes)
    rates = np.full((len(objects), len(columns)), np.nan)
    labels: list[list[str]] = [["" for _ in columns] for _ in objects]
    for i, obj in enumerate(objects):
        for j, scene in enumerate(scenes):
            cell = cells.get((obj, scene))
            if cell and cell.trials:
                rates[i, j] = cell.successes / cell.trials
                labels[i][j] = f"{cell.successes}/{cell.trials}"
            if reference:
                ref = reference.get(obj, {}).get(scene)
                if ref is not None:
                    rates[i, len(scenes) + j] = ref / ref_trials
                    labels[i][len(scenes) + j] = f"{ref}/{ref_trials}"
    fig, ax = plt.subplots(
        figsize=(2.0 + 1.6 * len(columns), 0.9 + 0.35 * len(objects))
    )
    image = ax.imshow(rates, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
    ax.set_xticks(range(len(columns)), columns)
    ax.set_yticks(range(len(objects)), objects)
    for i in range(len(objects)):
        for j in range(len(columns)):
            ax.text(j, i, labels[i][j], ha="center", va="center", fontsize=8)
    fig.colorbar(image, ax=ax, label="success rate")
    ax.set_title("Grasp success per object and surface")
    fig.tight_layout()
    path = out_dir / "success_heatmap.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _plot_paths(out_dir: Path, results: Sequence[TrialResult]) -> Path | None:
    """Planned vs executed grasp-point paths per axis (paper Fig. 6), one per scene."""
    with_paths = [r for r in _done(results) if r.paths.executed]
    if not with_paths:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # One trial per scene, the first in file order: a readable figure, not a tangle.
    chosen: dict[str, TrialRecord] = {}
    for record in with_paths:
        chosen.setdefault(record.scene, record)
    fig, axes = plt.subplots(
        len(chosen), 3, figsize=(12, 3.2 * len(chosen)), squeeze=False
    )
    for row, (_scene, record) in enumerate(sorted(chosen.items())):
        paths = record.paths
        t = np.asarray(paths.t or range(len(paths.executed)), dtype=float)
        planned = np.asarray(paths.planned, dtype=float)
        executed = np.asarray(paths.executed, dtype=float)
        for axis, name in enumerate("xyz"):
            ax = axes[row][axis]
            if planned.size:
                ax.plot(t[: len(planned)], planned[:, axis], "--", label="planned")
            ax.plot(t[: len(executed)], executed[:, axis], label="executed")
            ax.set_title(f"{record.trial_id}: {name}")
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"{name} [m]")
            ax.legend(fontsize=8)
    fig.tight_layout()
    path = out_dir / "paths.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
