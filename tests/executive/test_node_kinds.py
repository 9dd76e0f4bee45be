"""Node kinds: the registry covers every kind, each kind parses and builds, and a
new kind is one module plus one registry entry.

The toy kinds below stand for that "one module": a composite written from
scratch on :class:`NodeKind` and a decorator on :class:`DecoratorNodeKind`. They
are registered in a copy of the built-in registry; the module state is never
changed.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import py_trees
import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from executive.errors import TreeKeyError, UnwrittenKeyError
from executive.runner import preorder
from executive.trees import (
    BUILTIN_NODE_KINDS,
    NODE_KINDS,
    BuildContext,
    DecoratorKind,
    DecoratorSpec,
    Location,
    NodeKind,
    NodeSpec,
    ParseContext,
    SimTimeout,
    SkillSpec,
    build_tree,
    iter_nodes,
    load_tree,
    node_kinds,
)
from executive.trees.nodes import DecoratorNodeKind, FailedWith, NoSettings, Recover
from skills import node_path
from tests.executive.stubs import STUBS, Write
from tests.skills.fakes import FakeClock, make_context

# ------------------------------------------------------------ the registry


def test_registry_holds_every_kind_under_its_name() -> None:
    assert NODE_KINDS == (*BUILTIN_NODE_KINDS, "include")
    assert "include" not in BUILTIN_NODE_KINDS
    assert {k.value for k in DecoratorKind} <= set(BUILTIN_NODE_KINDS)
    for name, kind in BUILTIN_NODE_KINDS.items():
        assert kind.name == name
        assert kind.keys[0] == name, "the kind key comes first in the keys"
        assert len(set(kind.keys)) == len(kind.keys)


def test_registry_is_read_only() -> None:
    with pytest.raises(TypeError):
        BUILTIN_NODE_KINDS["chain"] = ChainKind()  # type: ignore[index]


def test_node_kinds_rejects_duplicates_and_include() -> None:
    with pytest.raises(ValueError, match="two node kinds are named 'sequence'"):
        node_kinds(*BUILTIN_NODE_KINDS.values(), BUILTIN_NODE_KINDS["sequence"])

    class Include(ChainKind):
        name = "include"

    with pytest.raises(ValueError, match="reserved for includes"):
        node_kinds(Include())


# ------------------------------------------------- parse -> build, per kind

LEAF = "{skill: write}"

#: kind -> (a node of that kind, the py_trees class it builds).
ROUND_TRIPS: dict[str, tuple[str, type[Behaviour]]] = {
    "sequence": (
        f"sequence: s\nmemory: true\nchildren: [{LEAF}]",
        py_trees.composites.Sequence,
    ),
    "selector": (
        f"selector: s\nmemory: false\nchildren: [{LEAF}]",
        py_trees.composites.Selector,
    ),
    "parallel": (
        f"parallel: p\npolicy: success_on_all\nchildren: [{LEAF}]",
        py_trees.composites.Parallel,
    ),
    "retry": (f"retry: {{attempts: 2}}\nchild: {LEAF}", py_trees.decorators.Retry),
    "timeout": (f"timeout: {{duration_s: 1.5}}\nchild: {LEAF}", SimTimeout),
    "repeat": (f"repeat: {{times: 2}}\nchild: {LEAF}", py_trees.decorators.Repeat),
    "until_success": (
        f"until_success: ~\nchild: {LEAF}",
        py_trees.decorators.FailureIsRunning,
    ),
    "inverter": (f"inverter: {{}}\nchild: {LEAF}", py_trees.decorators.Inverter),
    "failure_is_success": (
        f"failure_is_success: ~\nchild: {LEAF}",
        py_trees.decorators.FailureIsSuccess,
    ),
    "skill": ("skill: write\nparams: {value: 2.0}", Write),
    "recover": (
        f"recover: {{attempts: 2}}\nchild: {LEAF}\n"
        f"on: [{{failed_with: [slip], do: {LEAF}}}]",
        Recover,
    ),
    "failed_with": ("failed_with: [slip, missed_grasp]", FailedWith),
}


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def test_round_trips_cover_every_kind() -> None:
    assert set(ROUND_TRIPS) == set(BUILTIN_NODE_KINDS)


@pytest.mark.parametrize("kind", sorted(ROUND_TRIPS))
def test_each_kind_parses_and_builds(tmp_path: Path, kind: str) -> None:
    text, behaviour = ROUND_TRIPS[kind]
    node = textwrap.indent(text, "  ")
    path = write(tmp_path, "t.yaml", f"name: t\nroot:\n{node}\n")
    # a lone failed_with reads the failure key no node of its tree writes
    spec = load_tree(path, registry=STUBS, provided_keys=("failure",))
    node_kind = BUILTIN_NODE_KINDS[kind]
    assert isinstance(spec.root, node_kind.spec_type)
    assert spec.root.kind == kind
    assert spec.root.where == Location(source=path, line=3)
    root = build_tree(spec, STUBS)
    assert type(root) is behaviour
    assert [node_path(n) for n in preorder(root)] == [
        p for p, _ in iter_nodes(spec.root)
    ]


def test_a_kind_builds_only_its_own_spec(tmp_path: Path) -> None:
    path = write(tmp_path, "t.yaml", "name: t\nroot: {skill: write}\n")
    leaf = load_tree(path, registry=STUBS).root
    builder = _FailingBuilder()
    with pytest.raises(TypeError, match="'sequence' builds SequenceSpec"):
        BUILTIN_NODE_KINDS["sequence"].build_node(leaf, builder)


class _FailingBuilder:
    @property
    def skills(self) -> Any:
        return STUBS

    def build(self, spec: NodeSpec) -> Behaviour:
        raise AssertionError("not reached")


# --------------------------------------------- a new kind: one module, one line


@dataclass(frozen=True, slots=True, kw_only=True)
class ChainSpec:
    """``chain: NAME``: children in order, resuming (a sequence with memory)."""

    kind: ClassVar[str] = "chain"

    name: str
    children: tuple[NodeSpec, ...]
    where: Location


class ChainKind(NodeKind[ChainSpec]):
    name = "chain"
    keys = ("chain", "children")
    spec_type = ChainSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> ChainSpec:
        name = ctx.name(raw, self.name, default=self.name, line=ctx.where.line)
        children = ctx.children(raw, kind=self.name, name=name)
        return ChainSpec(name=name, children=children, where=ctx.where)

    def build(self, spec: ChainSpec, builder: BuildContext) -> Behaviour:
        return py_trees.composites.Sequence(
            name=spec.name,
            memory=True,
            children=[builder.build(child) for child in spec.children],
        )


class SuccessIsFailureKind(DecoratorNodeKind[NoSettings]):
    name = "success_is_failure"
    keys = ("success_is_failure", "name", "child")
    settings_type = NoSettings

    def decorate(self, child: Behaviour, settings: NoSettings, name: str) -> Behaviour:
        return py_trees.decorators.SuccessIsFailure(name=name, child=child)


#: The copy with the new kinds: the built-in registry plus one entry each.
WITH_TOYS = node_kinds(
    *BUILTIN_NODE_KINDS.values(), ChainKind(), SuccessIsFailureKind()
)

TOY_TREE = """
name: toy
root:
  chain: main
  children:
    - {skill: write, out: {value: pose}}
    - retry: {attempts: 2}
      child: {skill: read, in: {value: pose}}
    - {skill: read, in: {value: pose}}
    - {skill: read, in: {value: pose}}
    - success_is_failure: ~
      name: never
      child:
        failure_is_success: ~
        child: {skill: scripted}
    - include: part.yaml
"""

PART = """
name: part
root:
  chain: part
  children: [{skill: scripted}]
"""


def test_a_new_kind_needs_one_module_and_one_registry_entry(tmp_path: Path) -> None:
    path = write(tmp_path, "toy.yaml", TOY_TREE)
    write(tmp_path, "part.yaml", PART)
    spec = load_tree(path, registry=STUBS, node_kinds=WITH_TOYS)

    root = spec.root
    assert isinstance(root, ChainSpec)
    # Walks, unique names and includes work for the new kind unchanged.
    assert [p for p, _ in iter_nodes(root)] == [
        "main",
        "main/write",
        "main/retry",
        "main/retry/read",
        "main/read",
        "main/read#2",
        "main/never",
        "main/never/failure_is_success",
        "main/never/failure_is_success/scripted",
        "main/part",
        "main/part/scripted",
    ]
    never = root.children[4]
    assert isinstance(never, DecoratorSpec) and never.kind == "success_is_failure"
    assert isinstance(root.children[5], ChainSpec)
    assert sum(isinstance(n, SkillSpec) for _, n in iter_nodes(root)) == 6

    built = build_tree(spec, STUBS, node_kinds=WITH_TOYS)
    assert type(built) is py_trees.composites.Sequence and built.memory is True
    assert type(built.children[4]) is py_trees.decorators.SuccessIsFailure
    assert [node_path(n) for n in preorder(built)] == [p for p, _ in iter_nodes(root)]
    for node in preorder(built):
        node.setup(context=make_context(FakeClock()))
    built.tick_once()  # tick 1: main F, [S, S, S, S, F, I]  (never fails by design)
    assert built.status is Status.FAILURE
    assert "main" in py_trees.display.ascii_tree(built)

    # The module state is untouched: the built-in registry does not know 'chain'.
    assert "chain" not in BUILTIN_NODE_KINDS
    with pytest.raises(TreeKeyError, match="unknown node kind 'chain'") as info:
        load_tree(path, registry=STUBS)
    assert info.value.choices == NODE_KINDS
    with pytest.raises(TreeKeyError, match="unknown node kind 'chain'"):
        build_tree(spec, STUBS)


def test_a_new_kind_gets_the_generic_checks(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "toy.yaml",
        "name: t\nroot:\n  chain: c\n  memory: true\n  children: [{skill: write}]\n",
    )
    with pytest.raises(TreeKeyError) as info:
        load_tree(path, registry=STUBS, node_kinds=WITH_TOYS)
    assert (info.value.line, info.value.choices) == (4, ("chain", "children"))
    assert "unknown key 'memory' in chain node" in str(info.value)

    path.write_text("name: t\nroot: {squence: s}\n")
    with pytest.raises(TreeKeyError) as info:
        load_tree(path, registry=STUBS, node_kinds=WITH_TOYS)
    assert info.value.choices == (
        *NODE_KINDS[:-1],
        "chain",
        "success_is_failure",
        "include",
    )

    # The data-flow check reaches skills under the new kind.
    path.write_text(
        "name: t\nroot:\n  chain: c\n  children: [{skill: read, in: {value: pose}}]\n"
    )
    with pytest.raises(UnwrittenKeyError, match="node 'c/read' reads"):
        load_tree(path, registry=STUBS, node_kinds=WITH_TOYS)
