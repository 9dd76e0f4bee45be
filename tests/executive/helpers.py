"""Load, build and run a YAML tree on a FakeSim in a few lines; copy the shipped
trees with other approaches planned."""

from __future__ import annotations

import shutil
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

from common import configs_dir
from executive.runner import Runner, RunObserver, RunResult, RunSettings, SimClock
from executive.trees.builder import build_tree
from executive.trees.loader import load_tree
from tests.executive.fakes import FakeSim
from tests.executive.stubs import STUBS
from tests.skills.fakes import make_context

#: The approaches every shipped planner lists, in order of preference.
SHIPPED_APPROACHES = (
    "approaches: [sideways, sideways_wall_tilted, sideways_wall, sideways_tilted, "
    "angled, top_down]"
)


def tasks_planning(folder: Path, approaches: Sequence[str]) -> Path:
    """A copy of configs/tasks (its includes intact) whose planners plan only these.

    Returns:
        The copied tasks folder (``folder / "tasks"``).
    """
    tasks = folder / "tasks"
    shutil.copytree(configs_dir() / "tasks", tasks)
    listed = f"approaches: [{', '.join(approaches)}]"
    replaced = 0
    for tree in tasks.rglob("*.yaml"):
        text = tree.read_text()
        if SHIPPED_APPROACHES in text:
            tree.write_text(text.replace(SHIPPED_APPROACHES, listed))
            replaced += 1
    assert replaced, f"no task file lists {SHIPPED_APPROACHES!r}"
    return tasks


def write_tree(folder: Path, text: str, name: str = "tree.yaml") -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def run_tree(
    path: Path,
    *,
    budget_s: float = 10.0,
    tick_rate_hz: float = 10.0,
    seed: int = 0,
    observers: Sequence[RunObserver] = (),
    blackboard: Mapping[str, object] | None = None,
    sim: FakeSim | None = None,
) -> RunResult:
    spec = load_tree(path, registry=STUBS, provided_keys=tuple(blackboard or ()))
    root = build_tree(spec, STUBS)
    sim = sim if sim is not None else FakeSim()
    context = make_context(SimClock(sim), seed=seed)
    runner = Runner(
        root,
        sim=sim,
        context=context,
        settings=RunSettings(budget_s=budget_s, tick_rate_hz=tick_rate_hz),
        observers=observers,
        blackboard=blackboard,
    )
    return runner.run()
