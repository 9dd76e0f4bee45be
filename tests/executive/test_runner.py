"""The tick loop: lockstep with the sim, setup first, budget, determinism."""

from __future__ import annotations

import json
from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

from common.errors import InputError
from executive.errors import LockstepError, RunnerError, TickPeriodError
from executive.runner import (
    Runner,
    RunResult,
    RunSettings,
    RunStart,
    SimClock,
    TickRecord,
)
from executive.trees.builder import build_tree
from executive.trees.loader import load_tree
from skills import FailureReason
from tests.executive.fakes import FakeSim
from tests.executive.helpers import run_tree, write_tree
from tests.executive.stubs import STUBS
from tests.skills.fakes import FakeClock, make_context
from tests.skills.lifecycle import LifecycleTracker

WAIT = """
name: t
root:
  sequence: task
  memory: true
  children:
    - {skill: wait, name: settle, params: {duration_s: 0.5}}
    - {skill: scripted, name: done}
"""


class Recorder:
    """An observer that keeps everything it is told."""

    def __init__(self) -> None:
        self.starts: list[RunStart] = []
        self.ticks: list[TickRecord] = []
        self.results: list[RunResult] = []

    def on_start(self, start: RunStart) -> None:
        self.starts.append(start)

    def on_tick(self, record: TickRecord) -> None:
        self.ticks.append(record)

    def on_finish(self, result: RunResult) -> None:
        self.results.append(result)


def test_ticks_in_lockstep_with_the_sim(tmp_path: Path) -> None:
    sim = FakeSim(timestep_s=0.002, start_s=3.0)
    observer = Recorder()
    result = run_tree(
        write_tree(tmp_path, WAIT), tick_rate_hz=20.0, sim=sim, observers=[observer]
    )
    # settle runs 0.5 s: ticks at t0 + 0, 0.05, ..., 0.5 (11 ticks); done at 0.5.
    assert result.status == Status.SUCCESS
    assert result.ticks == 11
    assert result.sim_time_s == pytest.approx(0.5, abs=1e-12)
    assert result.start_sim_time_s == 3.0
    assert sim.advances == [0.05] * 10  # no advance after the last tick
    times = [r.sim_time_s for r in result.history]
    assert times == pytest.approx([3.0 + 0.05 * k for k in range(11)], abs=1e-12)
    assert result.node_paths == ("task", "task/settle", "task/done")
    assert result.statuses_of("task/settle")[:2] == (Status.RUNNING, Status.RUNNING)
    assert result.statuses_of("task/done")[-1] == Status.SUCCESS
    assert result.history[0].tip == "task/settle"
    assert result.history[-1].tip is None
    assert observer.starts[0].node_paths == result.node_paths
    assert observer.ticks == list(result.history)
    assert observer.results == [result]
    with pytest.raises(KeyError, match="nodes: task, task/settle, task/done"):
        result.statuses_of("task/nope")


def test_setup_on_every_node_before_the_first_tick(tmp_path: Path) -> None:
    spec = load_tree(write_tree(tmp_path, WAIT), registry=STUBS)
    root = build_tree(spec, STUBS)
    trackers = [LifecycleTracker(node) for node in root.iterate()]
    sim = FakeSim()
    context = make_context(SimClock(sim), seed=0)
    Runner(root, sim=sim, context=context, settings=RunSettings(budget_s=5.0)).run()
    for tracker in trackers:
        assert tracker.calls[0].method == "setup"
        assert tracker.count("setup") == 1
    leaves = [t for t in trackers if not t.behaviour.children]
    for tracker in leaves:
        tracker.assert_valid()


def test_budget_exhaustion_is_a_timeout_and_leaves_the_robot_safe(
    tmp_path: Path,
) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          sequence: task
          memory: true
          children:
            - {skill: scripted, name: move, params: {script: [running]}}
        """,
    )
    spec = load_tree(path, registry=STUBS)
    root = build_tree(spec, STUBS)
    move = root.children[0]
    tracker = LifecycleTracker(move)
    sim = FakeSim()
    context = make_context(SimClock(sim), seed=0)
    result = Runner(
        root, sim=sim, context=context, settings=RunSettings(budget_s=1.0)
    ).run()
    # ticks at 0.0 .. 1.0 s: 11 ticks, then the budget is spent.
    assert result.ticks == 11
    assert result.budget_exhausted
    assert result.status == Status.FAILURE
    assert result.failure is not None
    assert result.failure.reason is FailureReason.TIMEOUT
    assert result.failure.node == "task/move"
    assert result.failure.sim_time_s == pytest.approx(1.0)
    assert "run budget of 1 s" in result.failure.message
    assert result.failures_seen == (result.failure,)
    # The running skill was preempted: terminate(INVALID), robot left safe.
    tracker.assert_valid()
    assert tracker.terminations() == [Status.INVALID]
    assert root.status == Status.INVALID


def test_same_seed_same_run_other_seed_other_run(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          retry: {attempts: 5}
          child:
            sequence: try
            memory: true
            children:
              - {skill: noisy, name: a, params: {p_success: 0.3}}
              - {skill: noisy, name: b, params: {p_success: 0.3}}
        """,
    )

    def trace(seed: int) -> tuple[object, ...]:
        result = run_tree(path, seed=seed, budget_s=20.0)
        draw = py_trees.blackboard.Blackboard.get("/draw")
        data = result.as_json()
        data.pop("wall_time_s")
        return (json.dumps(data), result.history, draw)

    first, again = trace(7), trace(7)
    assert first == again
    assert trace(8) != first


def test_json_result(tmp_path: Path) -> None:
    result = run_tree(write_tree(tmp_path, WAIT))
    data = json.loads(json.dumps(result.as_json()))
    assert data["status"] == "success"
    assert data["failure"] is None
    assert data["ticks"] == 6
    assert data["sim_time_s"] == pytest.approx(0.5)
    assert data["wall_time_s"] >= 0.0
    assert set(data) == {
        "status",
        "failure",
        "failures_seen",
        "budget_exhausted",
        "sim_time_s",
        "wall_time_s",
        "ticks",
        "tick_period_s",
        "recoveries",
    }


def test_blackboard_is_reset_between_runs_and_seeded(tmp_path: Path) -> None:
    writer = write_tree(
        tmp_path, "name: w\nroot: {skill: write, params: {value: 3.0}}\n"
    )
    run_tree(writer)
    assert py_trees.blackboard.Blackboard.get("/value") == 3.0
    # A reader whose key is seeded by the run sees the seed, not the old value.
    reader = write_tree(tmp_path, "name: r\nroot: {skill: read}\n", name="r.yaml")
    result = run_tree(reader, blackboard={"value": 1.5})
    assert result.status == Status.SUCCESS
    assert py_trees.blackboard.Blackboard.get("/value") == 1.5
    # A second writer run clears the key before its first tick.
    spec = load_tree(writer, registry=STUBS)
    root = build_tree(spec, STUBS)
    sim = FakeSim()
    context = make_context(SimClock(sim), seed=0)

    class Check:
        def on_start(self, start: RunStart) -> None:
            assert not py_trees.blackboard.Blackboard.exists("/value")

        def on_tick(self, record: TickRecord) -> None:
            pass

        def on_finish(self, result: RunResult) -> None:
            pass

    Runner(
        root,
        sim=sim,
        context=context,
        settings=RunSettings(budget_s=1.0),
        observers=[Check()],
    ).run()


def test_misuse_is_reported(tmp_path: Path) -> None:
    spec = load_tree(write_tree(tmp_path, WAIT), registry=STUBS)
    sim = FakeSim()
    wrong = make_context(FakeClock(5.0), seed=0)
    runner = Runner(
        build_tree(spec, STUBS),
        sim=sim,
        context=wrong,
        settings=RunSettings(budget_s=1),
    )
    with pytest.raises(RunnerError, match="clock=SimClock"):
        runner.run()
    right = make_context(SimClock(sim), seed=0)
    runner = Runner(
        build_tree(spec, STUBS),
        sim=sim,
        context=right,
        settings=RunSettings(budget_s=1),
    )
    runner.run()
    with pytest.raises(RunnerError, match="runs once"):
        runner.run()


def test_lockstep_is_checked(tmp_path: Path) -> None:
    class Lagging(FakeSim):
        def advance(self, duration_s: float) -> None:
            super().advance(duration_s - self.timestep_s)

    spec = load_tree(write_tree(tmp_path, WAIT), registry=STUBS)
    sim = Lagging()
    context = make_context(SimClock(sim), seed=0)
    runner = Runner(
        build_tree(spec, STUBS),
        sim=sim,
        context=context,
        settings=RunSettings(budget_s=1),
    )
    with pytest.raises(LockstepError, match="whole number"):
        runner.run()


def test_tick_period_must_be_whole_physics_steps(tmp_path: Path) -> None:
    path = write_tree(tmp_path, WAIT)
    with pytest.raises(TickPeriodError, match=r"16\.67 physics steps") as info:
        run_tree(path, tick_rate_hz=30.0)  # 1/30 s over 2 ms steps
    assert isinstance(info.value, InputError)
    assert run_tree(path, tick_rate_hz=25.0).status == Status.SUCCESS


def test_settings_validate() -> None:
    assert RunSettings(budget_s=3.0).tick_period_s == pytest.approx(0.1)
    with pytest.raises(ValueError, match="budget_s"):
        RunSettings(budget_s=0.0)
    with pytest.raises(ValueError, match="tick_rate_hz"):
        RunSettings(budget_s=1.0, tick_rate_hz=-1.0)
