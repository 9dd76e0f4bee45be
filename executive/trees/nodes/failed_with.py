"""``failed_with: [reasons]``: a condition on why the run last failed.

It succeeds when the latest typed failure on the blackboard (key ``failure``,
:data:`skills.keys.FAILURE`, written by every skill and by ``timeout`` when they
fail) has one of the reasons, and fails otherwise (also when nothing has failed
yet). It never records a typed failure of its own: a false condition is a branch
not taken, not a robot failure. With ``selector`` it lets a tree act on the
reason; ``recover`` (``recover.py``) packages the common pattern.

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
from skills.failure import Failure, FailureReason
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
    """

    kind: ClassVar[str] = "failed_with"

    name: str
    reasons: tuple[FailureReason, ...]
    key: str
    where: Location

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
    """

    def __init__(
        self, name: str, reasons: tuple[FailureReason, ...], key: str = FAILURE
    ) -> None:
        super().__init__(name=name)
        self.reasons = frozenset(reasons)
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
        self.feedback_message = f"last failure {failure.reason.value} at {failure.node}"
        return Status.SUCCESS if holds else Status.FAILURE

    def _exists(self) -> bool:
        return bool(self._blackboard.exists("failure"))


class FailedWithKind(NodeKind[FailedWithSpec]):
    """``failed_with: [reasons]`` with ``name:`` and ``key:``."""

    name = FailedWithSpec.kind
    keys = ("failed_with", "name", "key")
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
        return FailedWithSpec(
            name=ctx.name(raw, "name", default=self.name),
            reasons=reasons,
            key=key,
            where=ctx.where,
        )

    def build(self, spec: FailedWithSpec, builder: BuildContext) -> Behaviour:
        """Build the condition (see :meth:`NodeKind.build`)."""
        behaviour: Behaviour = FailedWith(spec.name, spec.reasons, spec.key)
        return behaviour
