"""The campaign numbers in the docs, generated from the committed results.

A Markdown file marks each generated block with a start line naming what to put
there and the campaign directories (under ``docs/results/``) it comes from::

    <!-- numbers: table table1_paper table1_lucy -->
    ...generated, do not edit...
    <!-- end numbers -->

    <!-- numbers: paired table1_paper:table1_lucy table1_plus:table1_lucy -->
    <!-- end numbers -->

``table`` gives one row per campaign of the paper's Table 1 (its two surfaces,
``dining_table`` and ``coffee_table``): successes per surface with Wilson 95%
intervals, the total, the sum over the cells of ``|ours - reference|``, grasp
agreement, the safety stops against the referee's strong collisions (agreed,
on a lighter touch of the furniture, without furniture contact, missed), wall
time per trial and the trials with whole-body motion.
``paired`` gives, per pair ``A:B``, the exact McNemar test on the same seeds;
``reasons`` per campaign and surface the referee's failure reasons and the robot's
safety stops; ``planning`` per campaign what ``plan_grasp`` predicted against what
happened; ``rooms`` per room campaign (tidy-up, fetch) the task's completion,
objects moved, time, navigation collisions and the referee's reasons.

``python -m executive.campaign.docs_numbers`` rewrites the blocks of
docs/campaigns.md; ``--check`` exits 1 when they differ from the results (the test
suite runs the check, so the docs cannot drift from ``trials.jsonl``).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections import Counter
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from common import REPO_ROOT
from executive.campaign.agreement import (
    collision_agreement,
    finished,
    grasp_agreement,
    stopped,
)
from executive.campaign.compare import compare_campaigns
from executive.campaign.planning import format_share, planning_stats
from executive.campaign.provenance import read_manifest
from executive.campaign.recovery import recovery_stats
from executive.campaign.report import summarise, wilson_interval
from executive.campaign.results import TrialResult, read_results, results_file
from executive.campaign.spec import CampaignSpec, load_campaign

__all__ = ("DOCS", "RESULTS", "check", "render", "rewrite")

RESULTS = REPO_ROOT / "docs" / "results"
DOCS = REPO_ROOT / "docs" / "campaigns.md"

_BLOCK = re.compile(
    r"(?P<start><!-- numbers: (?P<kind>\w+) (?P<what>[^>]*?) -->\n)"
    r"(?P<body>.*?)"
    r"(?P<end><!-- end numbers -->)",
    re.DOTALL,
)


def _spec(root: Path, name: str) -> CampaignSpec | None:
    """The campaign file a results directory ran (its manifest, else by name)."""
    runs = read_manifest(root / name)
    candidates = [REPO_ROOT / runs[-1].campaign_file] if runs else []
    candidates.append(REPO_ROOT / "configs" / "campaigns" / f"{name}.yaml")
    for path in candidates:
        if path.is_file():
            return load_campaign(path)
    return None


#: Records already read, by file, size and modification time: one render reads a
#: campaign for several blocks, and a check followed by a rewrite renders twice.
_READ: dict[tuple[Path, int, int], tuple[TrialResult, ...]] = {}


def _records(root: Path, name: str) -> list[TrialResult]:
    path = results_file(root / name)
    if path is None:
        raise FileNotFoundError(f"{root / name} has no trials.jsonl(.gz)")
    stat = path.stat()
    key = (path.resolve(), stat.st_size, stat.st_mtime_ns)
    records = _READ.get(key)
    if records is None:
        records = _READ[key] = tuple(read_results(path))
    return list(records)


def _interval(successes: int, trials: int) -> str:
    ci = wilson_interval(successes, trials)
    return f"{successes} / {trials} [{ci.low:.2f}, {ci.high:.2f}]"


def _table(root: Path, names: Sequence[str]) -> str:
    rows = [
        "| campaign | dining table | coffee table | total | sum of \\|ours - paper\\| "
        "over the cells | outcome agreed | safety stops: agreed / on a lighter "
        "touch / without furniture contact / missed "
        "| wall s per trial | whole-body trials |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in names:
        results = _records(root, name)
        done = finished(results)
        cells = summarise(results)
        spec = _spec(root, name)
        per_scene = []
        for scene in ("dining_table", "coffee_table"):
            s = sum(c.successes for (o, sc), c in cells.items() if sc == scene)
            n = sum(c.trials for (o, sc), c in cells.items() if sc == scene)
            per_scene.append(_interval(s, n))
        total = sum(c.successes for c in cells.values())
        distance = "-"
        if spec is not None and spec.reference:
            distance = str(
                sum(
                    abs(c.successes - spec.reference[o][sc])
                    for (o, sc), c in cells.items()
                    if sc in spec.reference.get(o, {})
                )
            )
        grasp = grasp_agreement(results)
        hits = collision_agreement(results)
        timed = [r for r in done if r.wall_time_s > 0.0]
        wall = f"{np.mean([r.wall_time_s for r in timed]):.2f}" if timed else "-"
        whole_body = sum(1 for r in done if r.paths.min_m_cap < 1.0)
        rows.append(
            f"| `{name}` | {per_scene[0]} | {per_scene[1]} | **{total} / {len(done)}** "
            f"| {distance} | {grasp.outcome_agree} / {grasp.trials} "
            f"| {hits.agreed} / {hits.false_light} / {hits.false_none} / {hits.missed} "
            f"| {wall} "
            f"| {whole_body} / {len(done)} |"
        )
    return "\n".join(rows) + "\n"


def _paired(root: Path, pairs: Sequence[str]) -> str:
    rows = [
        "| A | B | pairs | successes A | successes B | only A | only B "
        "| exact McNemar p |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for pair in pairs:
        a, _, b = pair.partition(":")
        total = compare_campaigns(_records(root, a), _records(root, b)).total
        rows.append(
            f"| `{a}` | `{b}` | {total.pairs} | {total.successes_a} | "
            f"{total.successes_b} | {total.only_a} | {total.only_b} | "
            f"{total.mcnemar_p():.3g} |"
        )
    return "\n".join(rows) + "\n"


def _reasons(root: Path, names: Sequence[str]) -> str:
    """Per campaign and surface: the referee's reasons, and the robot's stops."""
    rows = [
        "| campaign | surface | failed | strong collision | slip | not grasped "
        "| other | safety stops (robot) | most stops |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in names:
        done = finished(_records(root, name))
        for scene in sorted({r.scene for r in done}, reverse=True):
            here = [r for r in done if r.scene == scene]
            failed = [r for r in here if not r.referee.success]
            count = {k: sum(r.referee.reason == k for r in failed) for k in _REASONS}
            other = len(failed) - sum(count.values())
            stops = [r for r in here if stopped(r)]
            most = Counter(r.object for r in stops).most_common(3)
            rows.append(
                f"| `{name}` | {scene} | {len(failed)} | {count['collision']} | "
                f"{count['slip']} | {count['not_grasped']} | {other} | {len(stops)} "
                f"| {', '.join(f'{o} x{n}' for o, n in most) or '-'} |"
            )
    return "\n".join(rows) + "\n"


def _planning(root: Path, names: Sequence[str]) -> str:
    """Per campaign: what plan_grasp predicted against what happened."""
    rows = [
        "| campaign | planned | approaches run | ended before moving | predicted fail: "
        "failed / succeeded | predicted feasible: failed / succeeded | precision "
        "| recall |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in names:
        stats = planning_stats(_records(root, name))
        if stats is None:
            rows.append(f"| `{name}` | 0 | - | - | - | - | - | - |")
            continue
        run = ", ".join(f"{a} x{n}" for a, n in stats.approaches.most_common())
        refused = ", ".join(f"{r} x{n}" for r, n in stats.refused.most_common())
        precision, recall = format_share(stats.precision), format_share(stats.recall)
        rows.append(
            f"| `{name}` | {stats.planned} | {run or '-'} | {refused or 'none'} "
            f"| {stats.true_positive} / {stats.false_positive} "
            f"| {stats.false_negative} / {stats.true_negative} | {precision} "
            f"| {recall} |"
        )
    return "\n".join(rows) + "\n"


def _recovery(root: Path, names: Sequence[str]) -> str:
    """Per campaign and failure reason: seen, recoveries run, helped."""
    rows = [
        "| campaign | trials with a recovery: succeeded | attempts per success "
        "| false successes | per reason: seen / recoveries run / helped |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name in names:
        stats = recovery_stats(_records(root, name))
        if stats is None:
            rows.append(f"| `{name}` | 0 | - | - | - |")
            continue
        per = stats.attempts_per_success
        reasons = "; ".join(
            f"{reason} {r.seen} / {r.answered} / {r.helped}"
            for reason, r in stats.by_reason.items()
        )
        rows.append(
            f"| `{name}` | {stats.with_recovery}: {stats.recovered} "
            f"| {'-' if per is None else f'{per:.2f}'} "
            f"| {len(stats.false_successes)} | {reasons} |"
        )
    return "\n".join(rows) + "\n"


def _rooms(root: Path, names: Sequence[str]) -> str:
    """Per room campaign: complete, objects moved, time, collisions, reasons."""
    rows = [
        "| campaign | complete (95 % interval) | objects moved | sim time per trial "
        "[s] | navigation collisions | false successes | the referee's reasons |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in names:
        records = finished(_records(root, name))
        n = len(records)
        won = sum(r.referee.success for r in records)
        to_move = sum(r.referee.objects_to_move or 0 for r in records)
        moved = (
            f"{sum(r.referee.objects_moved or 0 for r in records)} / {to_move}"
            if to_move
            else "-"
        )
        sim = np.array([r.sim_time_s for r in records]) if records else np.zeros(1)
        bumps = sum(r.referee.navigation_collisions or 0 for r in records)
        false = sum(r.succeeded and not r.referee.success for r in records)
        reasons = Counter(r.referee_reason for r in records if not r.referee.success)
        rows.append(
            f"| `{name}` | {_interval(won, n)} | {moved} "
            f"| {sim.mean():.0f} (max {sim.max():.0f}) | {bumps} | {false} "
            f"| {', '.join(f'{k} {v}' for k, v in reasons.most_common()) or '-'} |"
        )
    return "\n".join(rows) + "\n"


_REASONS = ("collision", "slip", "not_grasped")
_KINDS = {
    "table": _table,
    "paired": _paired,
    "reasons": _reasons,
    "planning": _planning,
    "recovery": _recovery,
    "rooms": _rooms,
}


def render(text: str, root: Path = RESULTS) -> str:
    """``text`` with every numbers block generated afresh.

    Args:
        text: Markdown with numbers blocks.
        root: the directory holding the campaign directories.

    Raises:
        ValueError: a block of an unknown kind.
    """

    def block(match: re.Match[str]) -> str:
        kind = match["kind"]
        if kind not in _KINDS:
            raise ValueError(
                f"unknown numbers block {kind!r}; valid choices: {', '.join(_KINDS)}"
            )
        body = _KINDS[kind](root, match["what"].split())
        return f"{match['start']}{body}{match['end']}"

    return _BLOCK.sub(block, text)


def check(path: Path = DOCS) -> bool:
    """Whether ``path``'s numbers blocks match the results."""
    text = path.read_text(encoding="utf-8")
    return render(text) == text


def rewrite(path: Path = DOCS) -> bool:
    """Regenerate ``path``'s blocks; ``True`` if anything changed."""
    text = path.read_text(encoding="utf-8")
    new = render(text)
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m executive.campaign.docs_numbers [--check] [FILE]``."""
    parser = argparse.ArgumentParser(prog="python -m executive.campaign.docs_numbers")
    parser.add_argument("file", nargs="?", type=Path, default=DOCS)
    parser.add_argument("--check", action="store_true", help="only compare")
    args = parser.parse_args(argv)
    if args.check:
        if check(args.file):
            return 0
        print(
            f"{args.file}: the numbers differ from docs/results; run "
            "`python -m executive.campaign.docs_numbers`",
            file=sys.stderr,
        )
        return 1
    changed = rewrite(args.file)
    print(f"{args.file}: {'rewritten' if changed else 'already up to date'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
