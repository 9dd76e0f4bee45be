"""``failed_with: [reasons]``: a condition on why the run last failed.

It succeeds when the latest typed failure on the blackboard (key ``failure``,
:data:`skills.keys.FAILURE`, written by every skill and by ``timeout`` when they
fail) has one of the reasons, and fails otherwise (also when nothing has failed
yet). It never records a typed failure of its own: a false condition is a branch
not taken, not a robot failure. With ``selector`` it lets a tree act on the
reason; ``recover`` (``recover.py``) packages the common pattern. With ``node:
NAME`` it also asks that the failure came from the node called ``NAME`` (the last
part of the failure's node path): "the look found nothing" rather than "something
found nothing" (tidy_table.yaml).

.. code-block:: yaml

    - selector: after_grasp_failure
      memory: false
      children:
        - sequence: regrasp
          memory: true
          children:
            - failed_with: [missed_grasp, slip]
            - skill: detect
            ...
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from py_trees.behaviour import Behaviour
from py_trees.common import Access, Status

from common.yaml_spec import line_of
from executive.errors import TreeValueError
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec
from executive.trees.nodes.reasons import parse_reasons
from skills.failure import NODE_PATH_SEPARATOR, Failure, FailureReason
from skills.keys import FAILURE, is_valid_key

__all__ = ("FailedWith", "FailedWithKind", "FailedWithSpec")


@dataclass(frozen=True, slots=True, kw_only=True)
class FailedWithSpec:
    """A ``failed_with`` condition.

    Attributes:
        name: the node name.
        reasons: the reasons that make it succeed.
        key: the blackboard key holding the failure.
        where: file and line.
        node: only a failure of the node with this name counts, or ``None``.
    """

    kind: ClassVar[str] = "failed_with"

    name: str
    reasons: tuple[FailureReason, ...]
    key: str
    where: Location
    node: str | None = None

    @property
    def children(self) -> tuple[NodeSpec, ...]:
        """None: a leaf."""
        return ()

    @property
    def reads(self) -> tuple[str, ...]:
        """The blackboard key it reads (for the data-flow check)."""
        return (self.key,)


class FailedWith(Behaviour):
    """SUCCESS when the latest failure on the blackboard has one of ``reasons``.

    Args:
        name: the node name.
        reasons: the reasons that make it succeed.
        key: the blackboard key holding the latest :class:`Failure`.
        node: only a failure of the node with this name counts, or ``None``.
    """

    def __init__(
        self,
        name: str,
        reasons: tuple[FailureReason, ...],
        key: str = FAILURE,
        node: str | None = None,
    ) -> None:
        super().__init__(name=name)
        self.reasons = frozenset(reasons)
        self.node = node
        self._blackboard = self.attach_blackboard_client(name=name)
        self._blackboard.register_key(
            key="failure", access=Access.READ, remap_to="/" + key
        )

    def update(self) -> Status:
        """Compare the latest failure's reason with the reasons."""
        failure = self._blackboard.get("failure") if self._exists() else None
        if not isinstance(failure, Failure):
            self.feedback_message = "no failure yet"
            return Status.FAILURE
        holds = failure.reason in self.reasons
        if self.node is not None:
            holds = holds and failure.node.split(NODE_PATH_SEPARATOR)[-1] == self.node
        self.feedback_message = f"last failure {failure.reason.value} at {failure.node}"
        return Status.SUCCESS if holds else Status.FAILURE

    def _exists(self) -> bool:
        return bool(self._blackboard.exists("failure"))


class FailedWithKind(NodeKind[FailedWithSpec]):
    """``failed_with: [reasons]`` with ``name:`` and ``key:``."""

    name = FailedWithSpec.kind
    keys = ("failed_with", "name", "key", "node")
    spec_type = FailedWithSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> FailedWithSpec:
        """Parse the condition (see :meth:`NodeKind.parse`)."""
        reasons = parse_reasons(raw, "failed_with", ctx)
        key = ctx.scalar(raw, "key")
        if key is None:
            key = FAILURE
        if not isinstance(key, str) or not is_valid_key(key):
            raise TreeValueError(
                f"invalid blackboard key {key!r} for failed_with",
                name=str(key),
                source=ctx.source,
                line=line_of(raw, ("key",)),
                fix="Use lower-case snake case, optionally with '/' namespaces",
            )
        node = ctx.scalar(raw, "node")
        if node is not None and not isinstance(node, str):
            raise TreeValueError(
                f"failed_with's node must be a node name, got {node!r}",
                name=str(node),
                source=ctx.source,
                line=line_of(raw, ("node",)),
            )
        return FailedWithSpec(
            name=ctx.name(raw, "name", default=self.name),
            reasons=reasons,
            key=key,
            where=ctx.where,
            node=node,
        )

    def build(self, spec: FailedWithSpec, builder: BuildContext) -> Behaviour:
        """Build the condition (see :meth:`NodeKind.build`)."""
        behaviour: Behaviour = FailedWith(spec.name, spec.reasons, spec.key, spec.node)
        return behaviour
