"""Decorator semantics as tick tables: SimTimeout in sim time, retry, repeat, ...

Status letters: R running, S success, F failure, I invalid. Each table comment
gives the root then its children, e.g. ``# tick 2: retry R, [F]``.
"""

from __future__ import annotations

import py_trees
import pytest
from py_trees.behaviours import Running, StatusQueue, Success
from py_trees.common import Status

from executive.errors import RunnerError
from executive.trees import builder
from executive.trees.decorators import SimTimeout
from skills import FailureReason
from tests.skills.fakes import FakeClock, make_context
from tests.skills.lifecycle import LifecycleTracker

R, S, F, INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID


def queue(*statuses: Status, eventually: Status | None = None) -> StatusQueue:
    return StatusQueue(name="child", queue=list(statuses), eventually=eventually)


def setup(root: py_trees.behaviour.Behaviour, clock: FakeClock) -> None:
    for node in root.iterate():
        node.setup(context=make_context(clock))


def test_sim_timeout_fails_at_the_deadline_in_sim_time() -> None:
    clock = FakeClock(10.0)
    child = Running(name="child")
    tracker = LifecycleTracker(child)
    timeout = SimTimeout(name="limit", child=child, duration_s=1.0)
    setup(timeout, clock)
    table = []
    for t in (10.0, 10.5, 11.0):
        clock.time_s = t
        timeout.tick_once()
        table.append((timeout.status, child.status))
    # t 10.0: limit R, [R]   (deadline 11.0)
    # t 10.5: limit R, [R]
    # t 11.0: limit F, [I]   (child preempted, typed timeout)
    assert table == [(R, R), (R, R), (F, INVALID)]
    assert timeout.failure is not None
    assert timeout.failure.reason is FailureReason.TIMEOUT
    assert timeout.failure.node == "limit"
    assert timeout.failure.sim_time_s == 11.0
    assert "'child' still running 1 s" in timeout.failure.message
    tracker.assert_valid()
    assert tracker.terminations() == [INVALID]


def test_sim_timeout_ignores_wall_time() -> None:
    clock = FakeClock(0.0)  # sim time frozen: however long the wall clock runs
    timeout = SimTimeout(name="limit", child=Running(name="child"), duration_s=1e-6)
    setup(timeout, clock)
    for _ in range(200):
        timeout.tick_once()
    assert timeout.status == R


def test_child_finishing_on_the_deadline_tick_wins() -> None:
    clock = FakeClock()
    timeout = SimTimeout(name="limit", child=queue(R, S), duration_s=0.5)
    setup(timeout, clock)
    timeout.tick_once()  # t 0.0: limit R, [R]
    clock.time_s = 0.5
    timeout.tick_once()  # t 0.5: limit S, [S]
    assert timeout.status == S


def test_deadline_restarts_on_reentry() -> None:
    clock = FakeClock()
    child = queue(R, S, R, R, R, eventually=R)
    timeout = SimTimeout(name="limit", child=child, duration_s=1.0)
    setup(timeout, clock)
    timeout.tick_once()  # t 0.0: R (deadline 1.0)
    clock.time_s = 0.9
    timeout.tick_once()  # t 0.9: S
    assert timeout.status == S
    timeout.tick_once()  # t 0.9: re-entered, deadline 1.9
    clock.time_s = 1.5
    timeout.tick_once()
    assert timeout.status == R
    clock.time_s = 1.9
    timeout.tick_once()
    assert timeout.status == F


def test_sim_timeout_needs_the_context() -> None:
    timeout = SimTimeout(name="limit", child=Success(name="child"), duration_s=1.0)
    with pytest.raises(RunnerError, match="needs setup"):
        timeout.setup()
    with pytest.raises(RunnerError, match="before setup"):
        timeout.tick_once()
    with pytest.raises(ValueError, match="must be > 0"):
        SimTimeout(name="limit", child=Success(name="c"), duration_s=0.0)


def test_retry_attempts_count_the_first_run() -> None:
    child = queue(F, F, S)
    retry = builder.retry(child, attempts=3)
    table = []
    for _ in range(3):
        retry.tick_once()
        table.append((retry.status, child.status))
    # tick 1: retry R, [F]
    # tick 2: retry R, [F]   (child re-initialised)
    # tick 3: retry S, [S]
    assert table == [(R, F), (R, F), (S, S)]

    child = queue(F, F, S)
    retry = builder.retry(child, attempts=2)
    retry.tick_once()
    retry.tick_once()
    # tick 2: retry F, [F]  (second failure is the last attempt)
    assert (retry.status, child.status) == (F, F)
    with pytest.raises(ValueError, match=">= 1"):
        builder.retry(Success(name="x"), attempts=0)


def test_until_success_retries_without_limit() -> None:
    child = queue(F, F, F, F, F, S)
    node = builder.until_success(child)
    statuses = []
    for _ in range(6):
        node.tick_once()
        statuses.append(node.status)
    # ticks 1-5: until_success R, [F]; tick 6: S, [S]
    assert statuses == [R, R, R, R, R, S]


def test_repeat_needs_n_successes_and_fails_on_failure() -> None:
    node = builder.repeat(queue(S, R, S), times=2)
    statuses = []
    for _ in range(3):
        node.tick_once()
        statuses.append(node.status)
    # tick 1: repeat R, [S]; tick 2: R, [R]; tick 3: S, [S]
    assert statuses == [R, R, S]
    node = builder.repeat(queue(S, F), times=3)
    node.tick_once()
    node.tick_once()
    assert node.status == F


def test_inverter_and_failure_is_success() -> None:
    inv = builder.inverter(queue(S, F, R))
    results = []
    for _ in range(3):
        inv.tick_once()
        results.append(inv.status)
    assert results == [F, S, R]
    opt = builder.failure_is_success(queue(F, R, S))
    results = []
    for _ in range(3):
        opt.tick_once()
        results.append(opt.status)
    assert results == [S, R, S]


def test_oneshot_runs_its_child_once() -> None:
    child = queue(R, S, F, eventually=F)
    node = builder.oneshot(child)
    for _ in range(4):
        node.tick_once()
    assert node.status == S
