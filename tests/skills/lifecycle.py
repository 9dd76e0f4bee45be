"""LifecycleTracker: records a behaviour's lifecycle calls and checks their order.

STYLE principle 18: ``setup`` once, then episodes of ``initialise`` -> ``update``
(one or more) -> ``terminate``, including on preemption. Like dm_control's
``HooksTracker``, it wraps the methods of one instance (a test object we own).

Grammar checked by :meth:`LifecycleTracker.assert_valid`::

    setup  episode*  [open episode]
    episode      = initialise update(R)* update(S|F) terminate(same status)
                 | initialise update(R)+ terminate(INVALID)          (preempted)
    after an episode, terminate(INVALID) alone is a reset by the parent
    open episode = initialise update(R)+                 (only if allow_open)

and ``terminate`` never changes ``status`` itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import py_trees
from py_trees.common import Status


@dataclass(frozen=True)
class Call:
    method: str
    status: Status | None = None  # update: returned; terminate: new_status


class LifecycleTracker:
    """Wraps ``setup``, ``initialise``, ``update`` and ``terminate`` of one node."""

    def __init__(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        self.behaviour = behaviour
        self.calls: list[Call] = []
        self.status_changed_in_terminate = False
        setup, initialise = behaviour.setup, behaviour.initialise
        update, terminate = behaviour.update, behaviour.terminate

        def tracked_setup(**kwargs: Any) -> None:
            self.calls.append(Call("setup"))
            setup(**kwargs)

        def tracked_initialise() -> None:
            self.calls.append(Call("initialise"))
            initialise()

        def tracked_update() -> Status:
            status = update()
            self.calls.append(Call("update", status))
            return status

        def tracked_terminate(new_status: Status) -> None:
            before = behaviour.status
            terminate(new_status)
            if behaviour.status != before:
                self.status_changed_in_terminate = True
            self.calls.append(Call("terminate", new_status))

        # Instance attributes shadow the class's methods; py_trees calls them.
        behaviour.setup = tracked_setup
        behaviour.initialise = tracked_initialise
        behaviour.update = tracked_update
        behaviour.terminate = tracked_terminate

    def count(self, method: str) -> int:
        return sum(1 for c in self.calls if c.method == method)

    def terminations(self) -> list[Status | None]:
        return [c.status for c in self.calls if c.method == "terminate"]

    def assert_valid(self, *, allow_open: bool = False) -> None:
        """Raise AssertionError when the calls break the lifecycle grammar."""
        calls = self.calls
        assert calls and calls[0].method == "setup", f"setup must come first: {calls}"
        assert self.count("setup") == 1, f"setup called {self.count('setup')} times"
        assert not self.status_changed_in_terminate, "terminate set self.status"
        i = 1
        finished = False  # the previous episode ended with SUCCESS / FAILURE
        while i < len(calls):
            call = calls[i]
            if call.method == "terminate":
                assert finished and call.status == Status.INVALID, (
                    f"terminate({call.status}) outside an episode at call {i}: {calls}"
                )
                finished = False  # a reset; a second one would be an error
                i += 1
                continue
            assert call.method == "initialise", f"expected initialise at {i}: {calls}"
            i += 1
            updates: list[Status | None] = []
            while i < len(calls) and calls[i].method == "update":
                updates.append(calls[i].status)
                i += 1
            assert updates, f"initialise without update at {i}: {calls}"
            assert all(s == Status.RUNNING for s in updates[:-1]), (
                f"update returned a final status and was ticked again: {updates}"
            )
            if i == len(calls):
                assert allow_open and updates[-1] == Status.RUNNING, (
                    f"episode never terminated: {updates}"
                )
                return
            end = calls[i]
            assert end.method == "terminate", f"expected terminate at {i}: {calls}"
            if updates[-1] == Status.RUNNING:
                assert end.status == Status.INVALID, (
                    f"a RUNNING node may only be stopped to INVALID, got {end.status}"
                )
                finished = False
            else:
                assert end.status == updates[-1], (
                    f"terminate({end.status}) after update returned {updates[-1]}"
                )
                finished = True
            i += 1
