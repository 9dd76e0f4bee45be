"""docs/trees.md stays true: its example trees load and build, its tables match."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Literal

from py_trees.common import Status

from common import SPEC_CONFIG
from executive import SkillRegistry, build_tree, load_tree
from executive.tree_spec import DecoratorKind, iter_nodes
from executive.trees import NODE_KINDS
from skills import Condition, Skill

DOC = Path(__file__).resolve().parents[2] / "docs" / "trees.md"


# Stand-ins with the params the examples use (the real skills come with world/).
@dataclass(frozen=True, slots=True, kw_only=True)
class DetectParams:
    __pydantic_config__ = SPEC_CONFIG
    object: str


@dataclass(frozen=True, slots=True, kw_only=True)
class AlignParams:
    __pydantic_config__ = SPEC_CONFIG
    standoff_m: float = 0.55


@dataclass(frozen=True, slots=True, kw_only=True)
class PregraspParams:
    __pydantic_config__ = SPEC_CONFIG
    surface: Literal["auto", "dining_table", "coffee_table"] = "auto"


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceParams:
    __pydantic_config__ = SPEC_CONFIG
    surface: str
    primitive: str = "auto"


class Detect(Skill[DetectParams]):
    Params = DetectParams
    OUTPUTS = MappingProxyType({"pose": "target_pose"})

    def update(self) -> Status:
        return Status.SUCCESS


class Align(Skill[AlignParams]):
    Params = AlignParams
    INPUTS = MappingProxyType({"target": "target_pose"})

    def update(self) -> Status:
        return Status.SUCCESS


class Pregrasp(Skill[PregraspParams]):
    Params = PregraspParams

    def update(self) -> Status:
        return Status.SUCCESS


class Grasp(Skill):
    INPUTS = MappingProxyType({"target": "target_pose"})

    def update(self) -> Status:
        return Status.SUCCESS


class Place(Skill[PlaceParams]):
    Params = PlaceParams

    def update(self) -> Status:
        return Status.SUCCESS


class Retreat(Skill):
    def update(self) -> Status:
        return Status.SUCCESS


class ObjectHeld(Condition):
    def holds(self) -> bool:
        return True


DOCS = SkillRegistry(
    {
        "detect": Detect,
        "align": Align,
        "pregrasp": Pregrasp,
        "grasp": Grasp,
        "place": Place,
        "retreat": Retreat,
        "object_held": ObjectHeld,
    }
)


def _examples() -> dict[str, str]:
    text = DOC.read_text(encoding="utf-8")
    found = re.findall(r"<!-- doc-tree: (\S+) -->\n```yaml\n(.*?)```", text, re.DOTALL)
    return dict(found)


def test_example_trees_load_and_build(tmp_path: Path) -> None:
    examples = _examples()
    assert set(examples) == {"grasp.yaml", "pick_and_place.yaml"}
    for name, body in examples.items():
        (tmp_path / name).write_text(body)
    spec = load_tree(
        tmp_path / "pick_and_place.yaml",
        registry=DOCS,
        args={"object": "noodles", "surface": "dining_table"},
    )
    paths = [p for p, _ in iter_nodes(spec.root)]
    assert "pick_and_place/pick/find/until_success/detect" in paths
    assert "pick_and_place/put_down/place_fallback" in paths
    root = build_tree(spec, DOCS)
    assert root.name == "pick_and_place"


def test_node_kind_table_lists_every_kind() -> None:
    text = DOC.read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `([a-z_]+):", text, flags=re.MULTILINE))
    assert rows == set(NODE_KINDS)
    assert {k.value for k in DecoratorKind} <= rows
