"""The report's figures (matplotlib, written as PNG beside report.md).

* ``success_heatmap.png``: the success rate per object and surface, ours beside
  the reference, in ``cividis`` (readable with every common colour-vision
  deficiency and in greyscale);
* ``difference_heatmap.png``: ours minus the reference per cell, in the diverging
  ``PuOr`` (purple below the paper, orange above; colour-blind safe);
* ``paths.png``: planned against executed grasp-point paths (the paper's Fig. 6).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from executive.trial.record import TrialRecord

if TYPE_CHECKING:
    from executive.campaign.report import CellStats

__all__ = ("TableLayout", "plot_difference", "plot_paths", "plot_success")


@dataclass(frozen=True, slots=True, kw_only=True)
class TableLayout:
    """How a campaign's table is laid out: its rows, columns and reference.

    Attributes:
        objects: the rows.
        scenes: the columns.
        reference: published successes per object and scene.
        ref_trials: trials per reference cell.
        ref_label: how the reference is named.
    """

    objects: Sequence[str]
    scenes: Sequence[str]
    reference: Mapping[str, Mapping[str, int]]
    ref_trials: int
    ref_label: str


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _annotated(
    path: Path,
    values: np.ndarray,
    labels: Sequence[Sequence[str]],
    *,
    rows: Sequence[str],
    columns: Sequence[str],
    cmap: str,
    vmin: float,
    vmax: float,
    title: str,
    bar: str,
) -> Path:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(2.0 + 1.6 * len(columns), 0.9 + 0.35 * len(rows)))
    image = ax.imshow(values, cmap=cmap, vmin=vmin, vmax=vmax, aspect="auto")
    ax.set_xticks(range(len(columns)), columns)
    ax.set_yticks(range(len(rows)), rows)
    norm = image.norm
    for i in range(len(rows)):
        for j in range(len(columns)):
            if not labels[i][j]:
                continue
            # Dark text on light cells, light on dark: readable in every colour map.
            shade = np.mean(image.cmap(norm(values[i, j]))[:3])
            ax.text(
                j,
                i,
                labels[i][j],
                ha="center",
                va="center",
                fontsize=8,
                color="black" if shade > 0.5 else "white",
            )
    fig.colorbar(image, ax=ax, label=bar)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_success(
    out_dir: Path, cells: Mapping[tuple[str, str], CellStats], table: TableLayout
) -> Path:
    """``success_heatmap.png``: the success rate per cell, ours and the reference."""
    objects, scenes, reference = table.objects, table.scenes, table.reference
    ref_trials, ref_label = table.ref_trials, table.ref_label
    columns = list(scenes)
    if reference:
        columns += [f"{s}\n({ref_label})" for s in scenes]
    rates = np.full((len(objects), len(columns)), np.nan)
    labels = [["" for _ in columns] for _ in objects]
    for i, obj in enumerate(objects):
        for j, scene in enumerate(scenes):
            cell = cells.get((obj, scene))
            if cell and cell.trials:
                rates[i, j] = cell.successes / cell.trials
                labels[i][j] = f"{cell.successes}/{cell.trials}"
            ref = reference.get(obj, {}).get(scene)
            if reference and ref is not None:
                rates[i, len(scenes) + j] = ref / ref_trials
                labels[i][len(scenes) + j] = f"{ref}/{ref_trials}"
    return _annotated(
        out_dir / "success_heatmap.png",
        rates,
        labels,
        rows=objects,
        columns=columns,
        cmap="cividis",
        vmin=0.0,
        vmax=1.0,
        title="Grasp success per object and surface",
        bar="success rate",
    )


def plot_difference(
    out_dir: Path, cells: Mapping[tuple[str, str], CellStats], table: TableLayout
) -> Path | None:
    """``difference_heatmap.png``: ours minus the reference rate, per cell.

    Returns:
        The file, or ``None`` without reference numbers.
    """
    objects, scenes, reference = table.objects, table.scenes, table.reference
    ref_trials, ref_label = table.ref_trials, table.ref_label
    if not reference:
        return None
    diff = np.full((len(objects), len(scenes)), np.nan)
    labels = [["" for _ in scenes] for _ in objects]
    for i, obj in enumerate(objects):
        for j, scene in enumerate(scenes):
            cell = cells.get((obj, scene))
            ref = reference.get(obj, {}).get(scene)
            if cell and cell.trials and ref is not None:
                diff[i, j] = cell.successes / cell.trials - ref / ref_trials
                labels[i][j] = f"{diff[i, j]:+.1f}"
    return _annotated(
        out_dir / "difference_heatmap.png",
        diff,
        labels,
        rows=objects,
        columns=list(scenes),
        cmap="PuOr_r",
        vmin=-1.0,
        vmax=1.0,
        title=f"Ours minus {ref_label}: success rate",
        bar=f"ours - {ref_label}",
    )


def plot_paths(out_dir: Path, records: Sequence[TrialRecord]) -> Path | None:
    """``paths.png``: planned vs executed grasp-point paths, one trial per scene.

    Returns:
        The file, or ``None`` when no trial has an executed path.
    """
    with_paths = [r for r in records if r.paths.executed]
    if not with_paths:
        return None
    plt = _pyplot()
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
