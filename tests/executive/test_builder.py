"""Specs -> py_trees: stock composites with explicit memory, policies, decorators.

The tick tables run trees built from YAML with scripted skills. Letters: R running,
S success, F failure, I invalid; ``# tick 1: root R, [S, R]``.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import py_trees
import pytest
from py_trees.common import ParallelPolicy, Status

from executive.errors import UnknownSkillError
from executive.runner import preorder
from executive.trees.builder import build_tree
from executive.trees.decorators import SimTimeout
from executive.trees.loader import load_tree
from executive.trees.registry import SkillRegistry
from executive.trees.spec import iter_nodes
from skills import node_path
from tests.executive.stubs import STUBS, Scripted, Write
from tests.skills.fakes import FakeClock, make_context

R, S, F, INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID


def build(tmp_path: Path, text: str) -> py_trees.behaviour.Behaviour:
    path = tmp_path / "tree.yaml"
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    root = build_tree(load_tree(path, registry=STUBS), STUBS)
    for node in preorder(root):
        node.setup(context=make_context(FakeClock()))
    return root


def statuses(root: py_trees.behaviour.Behaviour) -> tuple[Status, ...]:
    return tuple(n.status for n in preorder(root))


def test_structure_matches_the_spec(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(
        textwrap.dedent(
            """
            name: t
            root:
              selector: root
              memory: false
              children:
                - sequence: seq
                  memory: true
                  children:
                    - retry: {attempts: 4}
                      child: {skill: write, out: {value: pose}}
                    - timeout: {duration_s: 2.5}
                      child: {skill: scripted, params: {script: [running]}}
                - parallel: par
                  policy: success_on_all
                  synchronise: false
                  children:
                    - until_success: ~
                      child: {skill: scripted}
                    - inverter: {}
                      child: {skill: scripted}
                    - repeat: {times: 2}
                      child: {skill: scripted}
                    - failure_is_success: ~
                      child: {skill: scripted}
            """
        )
    )
    spec = load_tree(path, registry=STUBS)
    root = build_tree(spec, STUBS)
    assert isinstance(root, py_trees.composites.Selector) and root.memory is False
    seq, par = root.children
    assert isinstance(seq, py_trees.composites.Sequence) and seq.memory is True
    retry, timeout = seq.children
    assert isinstance(retry, py_trees.decorators.Retry) and retry.num_failures == 4
    writer = retry.decorated
    assert isinstance(writer, Write) and writer.outputs == {"value": "pose"}
    assert isinstance(timeout, SimTimeout) and timeout.duration_s == 2.5
    assert isinstance(timeout.decorated, Scripted)
    assert isinstance(par, py_trees.composites.Parallel)
    assert isinstance(par.policy, ParallelPolicy.SuccessOnAll)
    assert par.policy.synchronise is False
    kinds = [type(c) for c in par.children]
    assert kinds == [
        py_trees.decorators.FailureIsRunning,
        py_trees.decorators.Inverter,
        py_trees.decorators.Repeat,
        py_trees.decorators.FailureIsSuccess,
    ]
    # Built node paths are the spec's paths, in the same order.
    assert [node_path(n) for n in preorder(root)] == [
        p for p, _ in iter_nodes(spec.root)
    ]


def test_unknown_skill_in_another_registry(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text("name: t\nroot: {skill: write}\n")
    spec = load_tree(path, registry=STUBS)
    with pytest.raises(UnknownSkillError, match="no skills are registered"):
        build_tree(spec, SkillRegistry())


def test_sequence_memory_resumes_or_rechecks(tmp_path: Path) -> None:
    tree = """
        name: t
        root:
          sequence: root
          memory: {memory}
          children:
            - {{skill: scripted, name: guard, params: {{script: [success, failure]}}}}
            - {{skill: scripted, name: work, params: {{script: [running]}}}}
        """
    with_memory = build(tmp_path, tree.format(memory="true"))
    with_memory.tick_once()  # tick 1: root R, [S, R]
    with_memory.tick_once()  # tick 2: root R, [S, R]   (guard not re-ticked)
    assert statuses(with_memory) == (R, S, R)
    without = build(tmp_path, tree.format(memory="false"))
    without.tick_once()  # tick 1: root R, [S, R]
    without.tick_once()  # tick 2: root F, [F, I]      (guard re-checked, fails)
    assert statuses(without) == (F, F, INVALID)


def test_selector_memory(tmp_path: Path) -> None:
    tree = """
        name: t
        root:
          selector: root
          memory: {memory}
          children:
            - {{skill: scripted, name: best, params: {{script: [failure, success]}}}}
            - {{skill: scripted, name: fallback, params: {{script: [running]}}}}
        """
    with_memory = build(tmp_path, tree.format(memory="true"))
    with_memory.tick_once()  # tick 1: root R, [F, R]
    with_memory.tick_once()  # tick 2: root R, [I, R]   (locked on fallback)
    assert statuses(with_memory) == (R, INVALID, R)
    without = build(tmp_path, tree.format(memory="false"))
    without.tick_once()  # tick 1: root R, [F, R]
    without.tick_once()  # tick 2: root S, [S, I]      (higher priority wins)
    assert statuses(without) == (S, S, INVALID)


PARALLEL = """
    name: t
    root:
      parallel: root
      policy: {policy}
      {extra}
      children:
        - {{skill: scripted, name: a, params: {{script: [running, success]}}}}
        - {{skill: scripted, name: b, params: {{script: [running, running, success]}}}}
    """


def test_parallel_success_on_all(tmp_path: Path) -> None:
    root = build(tmp_path, PARALLEL.format(policy="success_on_all", extra=""))
    table = []
    for _ in range(3):
        root.tick_once()
        table.append(statuses(root))
    # tick 1: root R, [R, R]
    # tick 2: root R, [S, R]
    # tick 3: root S, [S, S]   (a, synchronised, is not re-ticked)
    assert table == [(R, R, R), (R, S, R), (S, S, S)]
    a = root.children[0]
    assert isinstance(a, Scripted) and a.updates == 2


def test_parallel_success_on_one(tmp_path: Path) -> None:
    root = build(tmp_path, PARALLEL.format(policy="success_on_one", extra=""))
    root.tick_once()  # tick 1: root R, [R, R]
    root.tick_once()  # tick 2: root S, [S, I]   (b stopped)
    assert statuses(root) == (S, S, INVALID)


def test_parallel_success_on_selected(tmp_path: Path) -> None:
    root = build(
        tmp_path, PARALLEL.format(policy="success_on_selected", extra="selected: [b]")
    )
    table = []
    for _ in range(3):
        root.tick_once()
        table.append(statuses(root))
    # tick 1: root R, [R, R]; tick 2: root R, [S, R]; tick 3: root S, [S, S]
    assert table == [(R, R, R), (R, S, R), (S, S, S)]


def test_parallel_fails_when_any_child_fails(tmp_path: Path) -> None:
    text = PARALLEL.format(policy="success_on_one", extra="").replace(
        "[running, running, success]", "[running, failure]"
    )
    root = build(tmp_path, text.replace("[running, success]", "[running]"))
    root.tick_once()  # tick 1: root R, [R, R]
    root.tick_once()  # tick 2: root F, [I, F]
    assert statuses(root) == (F, INVALID, F)
