"""Specs -> py_trees behaviours, separate from running them (STYLE principle 4).

:func:`build_tree` turns a validated :class:`executive.trees.spec.TreeSpec` into a
tree of stock py_trees composites and decorators, :class:`SimTimeout` and skill
leaves. A built tree can be inspected, drawn and ticked by hand in a test without a
runner. The decorator factories below are the reusable pieces the tree format
maps onto; code that builds trees directly uses them too.
"""

from __future__ import annotations

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy, ParallelPolicy

from executive.trees.decorators import SimTimeout
from executive.trees.registry import SkillRegistry
from executive.trees.spec import (
    DecoratorKind,
    DecoratorSpec,
    NodeSpec,
    ParallelPolicyKind,
    ParallelSpec,
    RepeatSettings,
    RetrySettings,
    SelectorSpec,
    SequenceSpec,
    SkillSpec,
    TimeoutSettings,
    TreeSpec,
)

__all__ = (
    "build_tree",
    "failure_is_success",
    "inverter",
    "oneshot",
    "repeat",
    "retry",
    "timeout",
    "until_success",
)


def build_tree(spec: TreeSpec | NodeSpec, registry: SkillRegistry) -> Behaviour:
    """Build behaviours from a spec.

    Args:
        spec: a tree from :func:`executive.trees.loader.load_tree`, or one of its nodes.
        registry: the registry the spec was validated against.

    Returns:
        The root behaviour; call ``setup(context=...)`` on every node before
        ticking (the runner does).

    Raises:
        executive.errors.UnknownSkillError: a skill the registry lacks (only when
            a different registry than the loader's is passed).
    """
    return _build(spec.root if isinstance(spec, TreeSpec) else spec, registry)


def _build(spec: NodeSpec, registry: SkillRegistry) -> Behaviour:
    if isinstance(spec, SkillSpec):
        cls = registry.get(spec.skill, source=spec.where.source, line=spec.where.line)
        return cls(
            name=spec.name,
            params=spec.params,
            inputs=spec.inputs,
            outputs=spec.outputs,
        )
    if isinstance(spec, SequenceSpec):
        return py_trees.composites.Sequence(
            name=spec.name,
            memory=spec.memory,
            children=[_build(c, registry) for c in spec.children],
        )
    if isinstance(spec, SelectorSpec):
        return py_trees.composites.Selector(
            name=spec.name,
            memory=spec.memory,
            children=[_build(c, registry) for c in spec.children],
        )
    if isinstance(spec, ParallelSpec):
        children = [_build(c, registry) for c in spec.children]
        return py_trees.composites.Parallel(
            name=spec.name, policy=_policy(spec, children), children=children
        )
    return _decorator(spec, _build(spec.child, registry))


def _policy(spec: ParallelSpec, children: list[Behaviour]) -> ParallelPolicy.Base:
    if spec.policy is ParallelPolicyKind.SUCCESS_ON_ONE:
        return ParallelPolicy.SuccessOnOne()
    if spec.policy is ParallelPolicyKind.SUCCESS_ON_ALL:
        return ParallelPolicy.SuccessOnAll(synchronise=spec.synchronise)
    chosen = [c for c in children if c.name in spec.selected]
    return ParallelPolicy.SuccessOnSelected(
        children=chosen, synchronise=spec.synchronise
    )


def _decorator(spec: DecoratorSpec, child: Behaviour) -> Behaviour:
    settings = spec.settings
    if spec.kind is DecoratorKind.RETRY:
        assert isinstance(settings, RetrySettings)  # the loader pairs kind and type
        return retry(child, attempts=settings.attempts, name=spec.name)
    if spec.kind is DecoratorKind.TIMEOUT:
        assert isinstance(settings, TimeoutSettings)
        return timeout(child, duration_s=settings.duration_s, name=spec.name)
    if spec.kind is DecoratorKind.REPEAT:
        assert isinstance(settings, RepeatSettings)
        return repeat(child, times=settings.times, name=spec.name)
    if spec.kind is DecoratorKind.UNTIL_SUCCESS:
        return until_success(child, name=spec.name)
    if spec.kind is DecoratorKind.INVERTER:
        return inverter(child, name=spec.name)
    return failure_is_success(child, name=spec.name)


def retry(child: Behaviour, *, attempts: int, name: str = "retry") -> Behaviour:
    """Re-run ``child`` after a failure, ``attempts`` runs in all.

    Each failed attempt but the last reports RUNNING; the child re-initialises on
    the next tick. The last failure fails the decorator.

    Args:
        child: the node to retry.
        attempts: runs in all, the first included (>= 1).
        name: the node name.

    Raises:
        ValueError: ``attempts`` < 1.
    """
    if attempts < 1:
        raise ValueError(f"retry attempts must be >= 1, got {attempts}")
    return py_trees.decorators.Retry(name=name, child=child, num_failures=attempts)


def timeout(child: Behaviour, *, duration_s: float, name: str = "timeout") -> Behaviour:
    """Fail ``child`` if it still runs ``duration_s`` of sim time after entry.

    Args:
        child: the node to limit.
        duration_s: the limit [s] of sim time.
        name: the node name.
    """
    return SimTimeout(name=name, child=child, duration_s=duration_s)


def repeat(child: Behaviour, *, times: int, name: str = "repeat") -> Behaviour:
    """Run ``child`` until it has succeeded ``times`` times; a failure fails.

    Args:
        child: the node to repeat.
        times: successes needed (>= 1).
        name: the node name.

    Raises:
        ValueError: ``times`` < 1.
    """
    if times < 1:
        raise ValueError(f"repeat times must be >= 1, got {times}")
    return py_trees.decorators.Repeat(name=name, child=child, num_success=times)


def until_success(child: Behaviour, *, name: str = "until_success") -> Behaviour:
    """Re-run ``child`` after every failure, without limit (bound it with a timeout).

    Args:
        child: the node to repeat until it succeeds.
        name: the node name.
    """
    return py_trees.decorators.FailureIsRunning(name=name, child=child)


def inverter(child: Behaviour, *, name: str = "inverter") -> Behaviour:
    """Swap SUCCESS and FAILURE of ``child``.

    Args:
        child: the node to invert.
        name: the node name.
    """
    return py_trees.decorators.Inverter(name=name, child=child)


def failure_is_success(
    child: Behaviour, *, name: str = "failure_is_success"
) -> Behaviour:
    """Report a failure of ``child`` as SUCCESS (an optional step).

    Args:
        child: the optional node.
        name: the node name.
    """
    return py_trees.decorators.FailureIsSuccess(name=name, child=child)


def oneshot(child: Behaviour, *, name: str = "oneshot") -> Behaviour:
    """Run ``child`` to success once; afterwards report SUCCESS without ticking it.

    Useful in code-built trees (calibration, a first look around); failures are
    retried on the next entry.

    Args:
        child: the node to run once.
        name: the node name.
    """
    return py_trees.decorators.OneShot(
        name=name, child=child, policy=OneShotPolicy.ON_SUCCESSFUL_COMPLETION
    )
