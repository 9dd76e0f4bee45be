"""How a typed failure travels from the failing leaf to the run's result.

After every tick the runner asks two questions of the tree:

- which typed failures happened on this tick (:func:`fresh_failures`): every
  :class:`skills.failure.FailureSource` whose status is FAILURE and whose failure
  carries this tick's sim time. They are all kept, including the ones a retry or
  a selector recovers from, for the log.
- when the root has failed, which failure caused it (:func:`find_failure`): the
  chain of FAILURE nodes from the root down, following each composite's
  ``current_child`` (the child that decided its status; for a selector, its last
  child whose branch recorded a typed failure, so a condition tried after a
  failed branch does not hide it) and each decorator's child; the deepest typed
  failure on that chain wins. A failure recovered by a
  retry or a selector is not on that chain, so it never becomes the run's failure.
  A ``recover`` node that gave up is the exception: its failure (the original
  one, with the history of the recoveries tried) is the cause.

A node that fails without a typed reason (an inverter over a success, a stock
py_trees behaviour) yields reason ``unspecified`` at the deepest failed node.
See ``docs/failures.md``.
"""

from __future__ import annotations

from collections.abc import Iterable

from py_trees.behaviour import Behaviour
from py_trees.common import Status
from py_trees.composites import Composite, Selector
from py_trees.decorators import Decorator

from skills.failure import Failure, FailureReason, FailureSource, node_path

__all__ = ("failure_chain", "find_failure", "fresh_failures", "typed_failure")


def typed_failure(node: Behaviour, now_s: float) -> Failure | None:
    """Return the failure ``node`` recorded on this tick, if any.

    Args:
        node: any node.
        now_s: this tick's sim time [s].

    Returns:
        The node's failure when the node is FAILURE now and the failure was
        recorded at ``now_s``; a failure from an earlier attempt is stale.
    """
    if node.status != Status.FAILURE or not isinstance(node, FailureSource):
        return None
    failure = node.failure
    if failure is None or failure.sim_time_s != now_s:
        return None
    return failure


def fresh_failures(nodes: Iterable[Behaviour], now_s: float) -> tuple[Failure, ...]:
    """Return every typed failure recorded on this tick, in the order given.

    A ``recover`` node that gives up restates a failure already seen (with its
    history); that restatement is not a new failure and is left out.

    Args:
        nodes: the tree's nodes.
        now_s: this tick's sim time [s].
    """
    found = (typed_failure(node, now_s) for node in nodes)
    return tuple(f for f in found if f is not None and not f.history)


def failure_chain(root: Behaviour, now_s: float | None = None) -> tuple[Behaviour, ...]:
    """Return the FAILURE nodes from ``root`` down to the deepest cause.

    Args:
        root: a node whose status is FAILURE.
        now_s: this tick's sim time [s]; with it, a failed selector's cause is
            its last child whose branch recorded a typed failure on this tick
            (a condition that fails after it, such as ``failed_with``, is a
            branch not taken and records none); without it, its last child.

    Returns:
        ``root`` first; empty when ``root`` has not failed.
    """
    chain: list[Behaviour] = []
    node: Behaviour | None = root
    while node is not None and node.status == Status.FAILURE:
        chain.append(node)
        node = _cause(node, now_s)
    return tuple(chain)


def _typed_below(node: Behaviour, now_s: float) -> bool:
    """Whether a typed failure of this tick lies on ``node``'s failure chain."""
    return any(typed_failure(n, now_s) is not None for n in failure_chain(node, now_s))


def find_failure(root: Behaviour, now_s: float) -> Failure | None:
    """Return the failure that made ``root`` fail on this tick.

    Args:
        root: the tree's root, just ticked.
        now_s: this tick's sim time [s].

    Returns:
        ``None`` when the root has not failed; else the deepest typed failure on
        the :func:`failure_chain`, or an ``unspecified`` failure at its deepest
        node when no node on it recorded a reason.
    """
    chain = failure_chain(root, now_s)
    if not chain:
        return None
    for node in chain:
        # A recover node that gave up speaks for everything below it: its
        # failure is the original one with the history of what was tried.
        failure = typed_failure(node, now_s)
        if failure is not None and failure.history:
            return failure
    for node in reversed(chain):
        failure = typed_failure(node, now_s)
        if failure is not None:
            return failure
    deepest = chain[-1]
    detail = f": {deepest.feedback_message}" if deepest.feedback_message else ""
    return Failure(
        reason=FailureReason.UNSPECIFIED,
        node=node_path(deepest),
        sim_time_s=now_s,
        message=(
            f"{type(deepest).__name__} {deepest.name!r} failed without a typed "
            f"reason{detail}"
        ),
    )


def _cause(node: Behaviour, now_s: float | None) -> Behaviour | None:
    if isinstance(node, Decorator):
        return node.decorated
    if isinstance(node, Selector) and now_s is not None:
        for child in reversed(node.children):
            if child.status == Status.FAILURE and _typed_below(child, now_s):
                return child
        return node.current_child
    if isinstance(node, Composite):
        # On FAILURE a sequence keeps the failed child, a selector its last child
        # and a parallel the first failed child as current_child.
        return node.current_child
    return None
