"""The tick loop: tick the tree, advance the simulation one tick period, repeat.

The runner is the one owner of the step loop (STYLE run-time model): each tick it
ticks the tree once at the current sim time, records every node's status, and
advances the simulation by the tick period; controllers inside ``world/`` run at
their own rate within that period. It stops when the root succeeds or fails, or
when the sim-time budget is spent (a ``timeout`` failure). Nothing here reads the
wall clock except to report how long the run took.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any, Protocol

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Access, Status
from pydantic import Field

from common.timing import whole_steps
from common.yaml_spec import SPEC_CONFIG
from executive.errors import LockstepError, RunnerError, TickPeriodError
from executive.trees.failures import find_failure, fresh_failures
from executive.trees.nodes.recover import Recover
from skills.context import SkillContext
from skills.failure import Failure, FailureReason, RecoveryAttempt, node_path

__all__ = (
    "RunObserver",
    "RunResult",
    "RunSettings",
    "RunStart",
    "Runner",
    "SimClock",
    "SimLike",
    "TickRecord",
    "preorder",
)

#: Slack when comparing sim times [s]: a run's sim time is a sum of float steps, so
#: the reads drift by ~1e-15 s per step; far below any physics step (~1e-3 s).
_TIME_EPS_S = 1e-9
#: How far the sim may land from ``now + tick period`` after advancing [s]: float
#: accumulation over one tick's steps is ~1e-13 s; a wrong step count is >= 1e-4 s.
_LOCKSTEP_TOL_S = 1e-6


class SimLike(Protocol):
    """What the runner needs of a simulation (``world.Sim`` provides it).

    ``advance`` must step whole physics steps and should reject a duration that is
    not a whole number of them; the runner checks the tick period against
    ``timestep_s`` before the first tick and the time it lands on after each
    advance.
    """

    @property
    def timestep_s(self) -> float:
        """Physics timestep [s]."""
        ...

    @property
    def time_s(self) -> float:
        """Current sim time [s]."""
        ...

    def advance(self, duration_s: float) -> None:
        """Step the simulation (and its controllers) by ``duration_s`` [s]."""
        ...


class SimClock:
    """A :class:`skills.context.Clock` that reads a simulation's time.

    Args:
        sim: the simulation the run ticks with.
    """

    def __init__(self, sim: SimLike) -> None:
        self._sim = sim

    def now(self) -> float:
        """Return the simulation's current time [s]."""
        return self._sim.time_s


@dataclass(frozen=True, slots=True, kw_only=True)
class RunSettings:
    """How to tick one run.

    Attributes:
        budget_s: sim time the tree may run [s]; when it is spent and the root
            still runs, the root is stopped and the run fails with ``timeout``.
        tick_rate_hz: ticks per sim second [Hz]; skills poll and command at this
            rate while the controllers run at their own inside the simulation.
            10 Hz leaves 5 control periods of the 50 Hz IK per tick.
    """

    __pydantic_config__ = SPEC_CONFIG

    budget_s: Annotated[float, Field(gt=0.0)]
    tick_rate_hz: Annotated[float, Field(gt=0.0)] = 10.0

    def __post_init__(self) -> None:
        if not self.budget_s > 0.0:
            raise ValueError(f"budget_s must be > 0, got {self.budget_s}")
        if not self.tick_rate_hz > 0.0:
            raise ValueError(f"tick_rate_hz must be > 0, got {self.tick_rate_hz}")

    @property
    def tick_period_s(self) -> float:
        """Sim time between ticks [s]."""
        return 1.0 / self.tick_rate_hz


@dataclass(frozen=True, slots=True, kw_only=True)
class TickRecord:
    """What one tick did.

    Attributes:
        tick: 0-based tick index.
        sim_time_s: sim time at which the tree was ticked [s].
        statuses: every node's status after the tick, in the order of
            :attr:`RunStart.node_paths`.
        tip: path of the deepest RUNNING node, or ``None``.
        failures: the typed failures recorded on this tick, recovered or not.
        recoveries: the recoveries (``recover`` nodes) that started or ended on
            this tick, as they stand after it.
    """

    tick: int
    sim_time_s: float
    statuses: tuple[Status, ...]
    tip: str | None
    failures: tuple[Failure, ...]
    recoveries: tuple[RecoveryAttempt, ...] = ()


@dataclass(frozen=True, slots=True, kw_only=True)
class RunStart:
    """What observers learn before the first tick.

    Attributes:
        root: the tree (for drawing it; do not tick it).
        node_paths: every node's path, parents before children.
        sim_time_s: sim time of the first tick [s].
        settings: the run settings.
    """

    root: Behaviour
    node_paths: tuple[str, ...]
    sim_time_s: float
    settings: RunSettings


@dataclass(frozen=True, slots=True, kw_only=True)
class RunResult:
    """The outcome of one run.

    Attributes:
        status: ``Status.SUCCESS`` or ``Status.FAILURE``.
        failure: what made the run fail, or ``None`` when it succeeded.
        failures_seen: every typed failure in order, also those recovered by a
            retry or a selector.
        budget_exhausted: whether the run ended because the budget was spent.
        start_sim_time_s: sim time of the first tick [s].
        sim_time_s: sim time from the first to the last tick [s].
        wall_time_s: wall time the loop took, setup excluded [s] (measured, never
            used in logic).
        ticks: ticks done.
        tick_period_s: sim time between ticks [s].
        node_paths: every node's path, parents before children.
        history: one record per tick.
        recoveries: every recovery a ``recover`` node ran, in the order they
            started (``skills.failure.RecoveryAttempt``).
    """

    status: Status
    failure: Failure | None
    failures_seen: tuple[Failure, ...]
    budget_exhausted: bool
    start_sim_time_s: float
    sim_time_s: float
    wall_time_s: float
    ticks: int
    tick_period_s: float
    node_paths: tuple[str, ...]
    history: tuple[TickRecord, ...]
    recoveries: tuple[RecoveryAttempt, ...] = ()

    @property
    def succeeded(self) -> bool:
        """Whether the tree succeeded."""
        return self.status == Status.SUCCESS

    def statuses_of(self, path: str) -> tuple[Status, ...]:
        """Return one node's status after every tick.

        Args:
            path: a node path from :attr:`node_paths`.

        Raises:
            KeyError: no node has that path; the message lists the paths.
        """
        try:
            index = self.node_paths.index(path)
        except ValueError:
            raise KeyError(
                f"no node {path!r}; nodes: {', '.join(self.node_paths)}"
            ) from None
        return tuple(record.statuses[index] for record in self.history)

    def as_json(self) -> dict[str, Any]:
        """Return the JSON form (without the per-tick history).

        Returns:
            ``status`` ("success"/"failure"), ``failure`` (``reason``, ``node``,
            ``sim_time``, ``message``) or ``None``, ``failures_seen``,
            ``budget_exhausted``, ``sim_time_s``, ``wall_time_s``, ``ticks``,
            ``tick_period_s``, ``recoveries``.
        """
        return {
            "status": self.status.value.lower(),
            "failure": None if self.failure is None else self.failure.as_json(),
            "failures_seen": [f.as_json() for f in self.failures_seen],
            "budget_exhausted": self.budget_exhausted,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "ticks": self.ticks,
            "tick_period_s": self.tick_period_s,
            "recoveries": [r.as_json() for r in self.recoveries],
        }


class RunObserver(Protocol):
    """Something that watches a run: the Rerun recorder, a world logger, a test."""

    def on_start(self, start: RunStart) -> None:
        """Called once after setup, before the first tick."""
        ...

    def on_tick(self, record: TickRecord) -> None:
        """Called after every tick, before the simulation advances."""
        ...

    def on_finish(self, result: RunResult) -> None:
        """Called once with the result."""
        ...


class Runner:
    """Ticks one tree in lockstep with one simulation, in sim time.

    Per tick: read the sim time, tick the tree once, record statuses and fresh
    failures, notify observers, stop on SUCCESS / FAILURE / spent budget, else
    advance the sim by the tick period and check it landed there.

    Before the first tick the runner calls ``setup(context=context)`` on every
    node (parents first), clears the blackboard keys the tree writes (so nothing
    leaks from an earlier run in this process) and writes ``blackboard`` seeds.

    Args:
        root: the built tree (:func:`executive.trees.builder.build_tree`).
        sim: the simulation.
        context: the run's context; its clock must read ``sim``'s time
            (use :class:`SimClock`).
        settings: tick rate and budget.
        observers: notified at start, after each tick and at the end.
        blackboard: key -> value written before the first tick (keys without the
            leading ``/``; pass the same keys to ``load_tree(provided_keys=...)``).
    """

    def __init__(
        self,
        root: Behaviour,
        *,
        sim: SimLike,
        context: SkillContext,
        settings: RunSettings,
        observers: Sequence[RunObserver] = (),
        blackboard: Mapping[str, object] | None = None,
    ) -> None:
        self._root = root
        self._sim = sim
        self._context = context
        self._settings = settings
        self._observers = tuple(observers)
        self._seeds = dict(blackboard or {})
        self._ran = False

    def run(self) -> RunResult:
        """Set up, tick until the tree finishes or the budget is spent.

        Returns:
            The result, also given to every observer's ``on_finish``.

        Raises:
            TickPeriodError: the tick period is not whole physics steps (bad
                input: an InputError).
            RunnerError: called twice, the context's clock does not read the sim's
                time, or a node returned an invalid status.
            LockstepError: the sim did not advance by the tick period.
            skills.errors.SkillSetupError: a skill's setup check failed.
        """
        if self._ran:
            raise RunnerError("a Runner runs once; build a new tree and Runner")
        self._ran = True
        self._check_period()
        nodes = preorder(self._root)
        for node in nodes:
            node.setup(context=self._context)
        self._check_clock()
        self._reset_blackboard(nodes)
        paths = tuple(node_path(node) for node in nodes)
        recovering = [node for node in nodes if isinstance(node, Recover)]
        start_s = self._sim.time_s
        start = RunStart(
            root=self._root,
            node_paths=paths,
            sim_time_s=start_s,
            settings=self._settings,
        )
        for observer in self._observers:
            observer.on_start(start)

        period_s = self._settings.tick_period_s
        history: list[TickRecord] = []
        seen: list[Failure] = []
        failure: Failure | None = None
        exhausted = False
        # Wall time is measured for the report only; no decision depends on it.
        wall_start = time.perf_counter()
        tick = 0
        while True:
            now_s = self._check_clock()
            self._root.tick_once()
            status = self._root.status
            if status == Status.INVALID:
                raise RunnerError(
                    "the root is INVALID after a tick: a behaviour returned an "
                    "invalid status from update()"
                )
            fresh = fresh_failures(nodes, now_s)
            seen.extend(fresh)
            tip = self._root.tip()
            changed = tuple(
                entry
                for node in recovering
                for entry in node.log
                if now_s in (entry.started_s, entry.ended_s)
            )
            record = TickRecord(
                tick=tick,
                sim_time_s=now_s,
                statuses=tuple(node.status for node in nodes),
                tip=None
                if tip is None or tip.status != Status.RUNNING
                else node_path(tip),
                failures=fresh,
                recoveries=changed,
            )
            history.append(record)
            for observer in self._observers:
                observer.on_tick(record)
            if status == Status.FAILURE:
                failure = find_failure(self._root, now_s)
                break
            if status == Status.SUCCESS:
                break
            if now_s - start_s + period_s > self._settings.budget_s + _TIME_EPS_S:
                failure = self._budget_failure(record, now_s)
                seen.append(failure)
                exhausted = True
                status = Status.FAILURE
                break
            expected_s = now_s + period_s
            self._sim.advance(period_s)
            if abs(self._sim.time_s - expected_s) > _LOCKSTEP_TOL_S:
                raise LockstepError(expected_s, self._sim.time_s)
            tick += 1
        wall_time_s = time.perf_counter() - wall_start
        recoveries = sorted(
            (entry for node in recovering for entry in node.log),
            key=lambda entry: entry.started_s,
        )

        result = RunResult(
            status=status,
            failure=failure,
            failures_seen=tuple(seen),
            budget_exhausted=exhausted,
            start_sim_time_s=start_s,
            sim_time_s=history[-1].sim_time_s - start_s,
            wall_time_s=wall_time_s,
            ticks=len(history),
            tick_period_s=period_s,
            node_paths=paths,
            history=tuple(history),
            recoveries=tuple(recoveries),
        )
        for observer in self._observers:
            observer.on_finish(result)
        return result

    def hold(
        self, duration_s: float, each_period: Callable[[], None] | None = None
    ) -> None:
        """After :meth:`run`, let the simulation run on without ticking the tree.

        The trial's hold check ("the object stays in the gripper") runs here, so
        the runner stays the one owner of the step loop. The time is advanced in
        tick periods (the last one shorter if needed), each checked for lockstep.

        Args:
            duration_s: sim time to run on [s]; a whole number of physics steps.
            each_period: called after each period (the robot's grip watch).

        Raises:
            RunnerError: the run has not happened yet, or the duration is negative.
            LockstepError: the sim did not advance as asked.
        """
        if not self._ran:
            raise RunnerError("hold() comes after run()")
        if not duration_s >= 0.0:
            raise RunnerError(f"hold duration must be >= 0 s, got {duration_s}")
        period_s = self._settings.tick_period_s
        end_s = self._sim.time_s + duration_s
        while self._sim.time_s < end_s - _TIME_EPS_S:
            step_s = min(period_s, end_s - self._sim.time_s)
            expected_s = self._sim.time_s + step_s
            self._sim.advance(step_s)
            if abs(self._sim.time_s - expected_s) > _LOCKSTEP_TOL_S:
                raise LockstepError(expected_s, self._sim.time_s)
            if each_period is not None:
                each_period()

    def _budget_failure(self, record: TickRecord, now_s: float) -> Failure:
        running = record.tip if record.tip is not None else node_path(self._root)
        # Preempt everything still running: each skill's terminate(INVALID)
        # leaves the robot safe.
        self._root.stop(Status.INVALID)
        return Failure(
            reason=FailureReason.TIMEOUT,
            node=running,
            sim_time_s=now_s,
            message=(
                f"run budget of {self._settings.budget_s:g} s of sim time spent "
                f"while {running!r} was running"
            ),
        )

    def _check_period(self) -> None:
        period_s = self._settings.tick_period_s
        if whole_steps(period_s, self._sim.timestep_s) is None:
            raise TickPeriodError(period_s, self._sim.timestep_s)

    def _check_clock(self) -> float:
        sim_s = self._sim.time_s
        clock_s = self._context.clock.now()
        if abs(clock_s - sim_s) > _TIME_EPS_S:
            raise RunnerError(
                f"the context's clock reads {clock_s} s but the sim is at {sim_s} s; "
                "build the context with clock=SimClock(sim)"
            )
        return clock_s

    def _reset_blackboard(self, nodes: Sequence[Behaviour]) -> None:
        for node in nodes:
            for client in node.blackboards:
                for key in client.write | client.exclusive:
                    py_trees.blackboard.Blackboard.unset(client.remappings[key])
        if self._seeds:
            client = py_trees.blackboard.Client(name="runner")
            for key, value in self._seeds.items():
                client.register_key(key=key, access=Access.WRITE)
                client.set(key, value, overwrite=True)


def preorder(root: Behaviour) -> tuple[Behaviour, ...]:
    """Return every node of a tree, parents before children, children in order.

    Args:
        root: the tree's root.
    """
    nodes: list[Behaviour] = [root]
    for child in root.children:
        nodes.extend(preorder(child))
    return tuple(nodes)
