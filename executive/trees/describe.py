"""A tree spec in words: every node with its kind, settings, params and ports.

``lucy tree --detail`` prints it; the lines are built from the validated spec (what
the file means once includes, arguments and defaults are applied), so what is
printed is what runs.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from executive.trees.nodes.failed_with import FailedWithSpec
from executive.trees.nodes.kind import NodeSpec
from executive.trees.nodes.recover import RecoverSpec
from executive.trees.nodes.skill import SkillSpec
from executive.trees.spec import TreeSpec

__all__ = ("describe_tree", "settings_text")


def settings_text(value: Any) -> str:
    """``name=value`` for every field of a settings or params dataclass.

    Args:
        value: a dataclass instance (or anything else: its repr).
    """
    if not dataclasses.is_dataclass(value) or isinstance(value, type):
        return repr(value)
    return ", ".join(
        f"{f.name}={getattr(value, f.name)!r}" for f in dataclasses.fields(value)
    )


def _node_line(spec: NodeSpec) -> str:
    if isinstance(spec, SkillSpec):
        parts = [f"skill {spec.skill}"]
        if spec.inputs:
            ins = ", ".join(
                f"{p}<-{k}" + (" (if written)" if k in spec.optional_inputs else "")
                for p, k in spec.inputs.items()
            )
            parts.append(f"reads {ins}")
        if spec.outputs:
            outs = ", ".join(f"{p}->{k}" for p, k in spec.outputs.items())
            parts.append(f"writes {outs}")
        parts.append(f"params: {settings_text(spec.params)}")
        return f"{spec.name} [{'; '.join(parts)}]"
    if isinstance(spec, RecoverSpec):
        branches = "; ".join(
            f"{'/'.join(r.value for r in b.reasons)} -> {b.node.name}"
            for b in spec.branches
        )
        return (
            f"{spec.name} [recover: attempts={spec.settings.attempts}; "
            f"on failure: {branches}]"
        )
    if isinstance(spec, FailedWithSpec):
        reasons = ", ".join(r.value for r in spec.reasons)
        return f"{spec.name} [failed_with: {reasons}; reads {spec.key}]"
    fields = [
        f"{f.name}={getattr(spec, f.name)!r}"
        for f in dataclasses.fields(spec)
        if f.name not in ("name", "children", "child", "where", "kind")
    ]
    settings = getattr(spec, "settings", None)
    if settings is not None:
        fields = [f for f in fields if not f.startswith("settings=")]
        fields.append(settings_text(settings))
    text = ", ".join(x for x in fields if x)
    return f"{spec.name} [{spec.kind}{': ' + text if text else ''}]"


def describe_tree(spec: TreeSpec) -> list[str]:
    """Lines describing a tree: one per node, indented by depth.

    Args:
        spec: a validated tree.

    Returns:
        The lines, the success criterion and the files first.
    """
    lines = [
        f"success: {spec.success.name} ({spec.success.summary})",
        f"files: {', '.join(str(f) for f in spec.files)}",
    ]
    if spec.args:
        lines.append("args: " + ", ".join(f"{k}={v!r}" for k, v in spec.args.items()))

    def walk(node: NodeSpec, depth: int) -> None:
        lines.append("  " * depth + _node_line(node))
        for child in node.children:
            walk(child, depth + 1)

    walk(spec.root, 0)
    return lines
