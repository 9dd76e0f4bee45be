"""The runner against the real world.Sim: lockstep in its sim time, period check."""

from __future__ import annotations

from pathlib import Path

import pytest
from py_trees.common import Status

from executive.errors import TickPeriodError
from executive.runner import Runner, RunResult, RunSettings, SimClock
from executive.trees import build_tree, load_tree
from skills import FailureReason
from tests.executive.helpers import write_tree
from tests.executive.stubs import STUBS
from tests.skills.fakes import make_context
from world.sim import Sim

TREE = """
name: t
root:
  sequence: task
  memory: true
  children:
    - timeout: {duration_s: 0.3}
      child: {skill: wait, name: hold, params: {duration_s: 5.0}}
"""


@pytest.fixture(scope="module")
def sim() -> Sim:
    return Sim.load("dining_table", "noodle_box")


def _run(sim: Sim, path: Path, tick_rate_hz: float) -> RunResult:
    sim.reset(0)
    root = build_tree(load_tree(path, registry=STUBS), STUBS)
    context = make_context(SimClock(sim), seed=0)
    settings = RunSettings(budget_s=2.0, tick_rate_hz=tick_rate_hz)
    return Runner(root, sim=sim, context=context, settings=settings).run()


def test_ticks_in_the_real_sims_time(sim: Sim, tmp_path: Path) -> None:
    result = _run(sim, write_tree(tmp_path, TREE), 10.0)
    assert result.status == Status.FAILURE
    times = [r.sim_time_s for r in result.history]
    assert times == pytest.approx([0.0, 0.1, 0.2, 0.3])
    assert sim.time_s == pytest.approx(0.3)
    assert result.failure is not None
    assert result.failure.reason is FailureReason.TIMEOUT


def test_period_not_whole_steps_is_rejected_before_the_first_tick(
    sim: Sim, tmp_path: Path
) -> None:
    with pytest.raises(TickPeriodError):
        _run(sim, write_tree(tmp_path, TREE), 30.0)
    assert sim.time_s == 0.0
