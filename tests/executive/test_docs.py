"""docs/trees.md stays true: its example trees load and build, its tables match."""

from __future__ import annotations

import re
from pathlib import Path

from executive.trees import build_tree, default_registry, load_tree
from executive.trees.loader import NODE_KINDS
from executive.trees.spec import DecoratorKind, iter_nodes

DOC = Path(__file__).resolve().parents[2] / "docs" / "trees.md"
TASKS = Path(__file__).resolve().parents[2] / "configs" / "tasks"


def _examples() -> dict[str, str]:
    text = DOC.read_text(encoding="utf-8")
    found = re.findall(r"<!-- doc-tree: (\S+) -->\n```yaml\n(.*?)```", text, re.DOTALL)
    return dict(found)


def test_example_trees_are_the_shipped_ones_and_load() -> None:
    examples = _examples()
    assert set(examples) == {"grasp.yaml", "pick_and_place.yaml"}
    registry = default_registry()
    for name, body in examples.items():
        shipped = TASKS / name
        assert body == shipped.read_text(encoding="utf-8"), f"{name} differs"
        spec = load_tree(shipped, registry=registry)
        root = build_tree(spec, registry)
        assert root.name == spec.root.name
    paths = [
        p
        for p, _ in iter_nodes(
            load_tree(TASKS / "pick_and_place.yaml", registry=registry).root
        )
    ]
    assert "pick_and_place/pick/find/retry/detect" in paths


def test_node_kind_table_lists_every_kind() -> None:
    text = DOC.read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `([a-z_]+):", text, flags=re.MULTILINE))
    assert rows == set(NODE_KINDS)
    assert {k.value for k in DecoratorKind} <= rows
