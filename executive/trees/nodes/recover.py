"""``recover``: try the child; on failure, run the recovery branch for its reason.

.. code-block:: yaml

    - recover: {attempts: 3}
      name: pick_up
      child: {include: pick.yaml}
      on:
        - failed_with: [missed_grasp, slip]
          name: regrasp            # optional: names the branch's node
          do: {include: recoveries/regrasp.yaml}
        - failed_with: collision
          do: {include: recoveries/collision.yaml}

The child runs first. When it fails, the failure's reason (the typed failure the
failing node wrote to the blackboard key ``failure``; the failure chain of the
child when nothing fresh is there) picks the first branch whose ``failed_with``
lists it, and that branch runs from the next tick: a branch does the whole rest of
the job (look again, grasp again, ...), so its success is the node's success. When
a branch fails, its failure is answered the same way by the next branch, while
recoveries remain (``attempts``: recovery branches run in all, per entry). When no
branch fits the reason or the attempts are spent, the node fails with the child's
original failure, restated at this tick with the history of what was tried
(:attr:`skills.failure.Failure.history`); the run's failure is then that one.

Every recovery it runs is logged (:class:`skills.failure.RecoveryAttempt`: the
failure it answered, the branch, when, and whether it helped) in :attr:`Recover.log`,
which the runner gathers into the run's result and the trial record.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Annotated, Any, ClassVar

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Access, Status
from pydantic import Field

from common.yaml_spec import SPEC_CONFIG, line_of
from executive.errors import RunnerError, TreeKeyError, TreeValueError
from executive.trees.failures import find_failure
from executive.trees.nodes.context import ParseContext, check_keys, unique_names
from executive.trees.nodes.decorator import parse_child, parse_settings
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec
from executive.trees.nodes.reasons import parse_reasons
from skills.context import Clock, SkillContext
from skills.failure import (
    NODE_PATH_SEPARATOR,
    Failure,
    FailureReason,
    RecoveryAttempt,
    node_path,
)
from skills.keys import FAILURE

__all__ = (
    "Recover",
    "RecoverKind",
    "RecoverSettings",
    "RecoverSpec",
    "RecoveryBranchSpec",
)

#: The keys of one entry under ``on:``.
BRANCH_KEYS = ("failed_with", "name", "do")


@dataclass(frozen=True, slots=True, kw_only=True)
class RecoverSettings:
    """``recover: {attempts: N}``.

    Attributes:
        attempts: recovery branches run in all, per entry of the node (>= 1).
    """

    __pydantic_config__ = SPEC_CONFIG
    attempts: Annotated[int, Field(ge=1, le=100)] = 2


@dataclass(frozen=True, slots=True, kw_only=True)
class RecoveryBranchSpec:
    """One entry under ``on:``.

    Attributes:
        reasons: the failure reasons it answers.
        node: the branch's node (``do:``), named by ``name:`` when given.
        where: the entry's file and line.
    """

    reasons: tuple[FailureReason, ...]
    node: NodeSpec
    where: Location


@dataclass(frozen=True, slots=True, kw_only=True)
class RecoverSpec:
    """A ``recover`` node.

    Attributes:
        name: the node name.
        settings: how many recoveries it may run.
        child: the node it tries first.
        branches: the recovery branches, in the order written.
        where: file and line.
    """

    kind: ClassVar[str] = "recover"

    name: str
    settings: RecoverSettings
    child: NodeSpec
    branches: tuple[RecoveryBranchSpec, ...]
    where: Location

    @property
    def children(self) -> tuple[NodeSpec, ...]:
        """The child, then each branch's node."""
        return (self.child, *(b.node for b in self.branches))

    @property
    def reads(self) -> tuple[str, ...]:
        """The blackboard key it reads (for the data-flow check)."""
        return (FAILURE,)

    @property
    def writes(self) -> tuple[str, ...]:
        """The blackboard key it writes when it gives up."""
        return (FAILURE,)


class Recover(py_trees.composites.Composite):
    """The behaviour of ``recover`` (the module docstring gives the rules).

    Its children are the child, then the branches' nodes. It is a
    :class:`skills.failure.FailureSource`: when it gives up, :attr:`failure` is
    the child's original failure with the history.

    Args:
        name: the node name.
        child: the node to try first.
        branches: ``(reasons, node)`` per recovery branch, in priority order.
        attempts: recovery branches run in all, per entry (>= 1).
    """

    def __init__(
        self,
        name: str,
        child: Behaviour,
        branches: Sequence[tuple[Sequence[FailureReason], Behaviour]],
        attempts: int,
    ) -> None:
        if attempts < 1:
            raise ValueError(f"recover attempts must be >= 1, got {attempts}")
        if not branches:
            raise ValueError("recover needs at least one branch")
        super().__init__(name=name, children=[child, *(b for _, b in branches)])
        self.attempts = attempts
        self._reasons = tuple(frozenset(r) for r, _ in branches)
        self._blackboard = self.attach_blackboard_client(name=name)
        self._blackboard.register_key(
            key="failure", access=Access.WRITE, remap_to="/" + FAILURE
        )
        self._clock: Clock | None = None
        self._failure: Failure | None = None
        self._original: Failure | None = None
        self._used = 0
        self._entry: list[int] = []  # indices into log of this entry's recoveries
        #: Every recovery this node ran in the run, in order.
        self.log: list[RecoveryAttempt] = []

    # ----------------------------------------------------------------- setup

    def setup(self, **kwargs: Any) -> None:
        """Take the clock from the run's context; forget earlier runs' recoveries.

        Raises:
            RunnerError: no ``context=SkillContext(...)``.
        """
        context = kwargs.get("context")
        if not isinstance(context, SkillContext):
            raise RunnerError(
                f"recover {self.name!r} needs setup(context=SkillContext(...))"
            )
        self._clock = context.clock
        self.log = []

    @property
    def failure(self) -> Failure | None:
        """The failure it gave up with most recently, or ``None``."""
        return self._failure

    # ------------------------------------------------------------------ tick

    def tick(self) -> Iterator[Behaviour]:
        """Tick the running child or branch; on failure pick the next branch."""
        if self.status != Status.RUNNING:
            self.current_child = self.children[0]
            self._original = None
            self._used = 0
            self._entry = []
            self.initialise()
        running = self.current_child
        assert running is not None  # set above, kept while RUNNING
        yield from running.tick()
        now = self._now()
        if running.status == Status.RUNNING:
            self.status = Status.RUNNING
            yield self
            return
        in_branch = running is not self.children[0]
        if running.status == Status.SUCCESS:
            if in_branch:
                self._close(now, "helped", None)
            self.stop(Status.SUCCESS)
            yield self
            return
        failure = self._failure_of(running, now)
        if in_branch:
            self._close(now, "failed", failure.reason)
        if self._original is None:
            self._original = failure
        index = self._branch_for(failure.reason)
        if index is None or self._used >= self.attempts:
            self._give_up(now, failure, index is None)
            self.stop(Status.FAILURE)
            yield self
            return
        self._used += 1
        branch = self.children[1 + index]
        self.log.append(
            RecoveryAttempt(
                recover=node_path(self),
                attempt=self._used,
                reason=failure.reason,
                failed_node=failure.node,
                message=failure.message,
                branch=node_path(branch),
                started_s=now,
            )
        )
        self._entry.append(len(self.log) - 1)
        self.current_child = branch
        self.status = Status.RUNNING
        self.feedback_message = f"recovering from {failure.reason.value}"
        yield self

    def stop(self, new_status: Status = Status.INVALID) -> None:
        """As py_trees' composites; a branch preempted from above is ``stopped``."""
        if (
            new_status == Status.INVALID
            and self.status == Status.RUNNING
            and self.current_child is not self.children[0]
            and self._clock is not None
        ):
            self._close(self._now(), "stopped", None)
        super().stop(new_status)

    # --------------------------------------------------------------- helpers

    def _failure_of(self, node: Behaviour, now: float) -> Failure:
        """The failure ``node`` just failed with.

        The one on the blackboard when it is fresh and from within ``node``, else
        the cause on ``node``'s failure chain.
        """
        written = (
            self._blackboard.get("failure")
            if self._blackboard.exists("failure")
            else None
        )
        prefix = node_path(node)
        if (
            isinstance(written, Failure)
            and written.sim_time_s == now
            and (
                written.node == prefix
                or written.node.startswith(prefix + NODE_PATH_SEPARATOR)
            )
        ):
            return written
        found = find_failure(node, now)
        assert found is not None  # node is FAILURE: there is always a chain
        return found

    def _branch_for(self, reason: FailureReason) -> int | None:
        for index, reasons in enumerate(self._reasons):
            if reason in reasons:
                return index
        return None

    def _close(self, now: float, outcome: str, reason: FailureReason | None) -> None:
        if not self._entry:
            return
        index = self._entry[-1]
        entry = self.log[index]
        if entry.ended_s is not None:
            return
        self.log[index] = dataclasses.replace(
            entry, ended_s=now, outcome=outcome, branch_failure=reason
        )

    def _give_up(self, now: float, latest: Failure, no_branch: bool) -> None:
        original = self._original if self._original is not None else latest
        history = tuple(self.log[i] for i in self._entry)
        if no_branch and history:
            why = f"no recovery for {latest.reason.value}"
        elif no_branch:
            why = f"no recovery branch for {latest.reason.value}"
        else:
            why = f"{self._used} recover{'y' if self._used == 1 else 'ies'} spent"
        tried = ", ".join(
            f"{h.branch.rsplit(NODE_PATH_SEPARATOR, 1)[-1]}: {h.outcome}"
            + (f" ({h.branch_failure.value})" if h.branch_failure else "")
            for h in history
        )
        message = f"{original.message} [{why}" + (f"; tried {tried}]" if tried else "]")
        self._failure = dataclasses.replace(
            original, sim_time_s=now, message=message, history=history
        )
        self._blackboard.set("failure", self._failure, overwrite=True)
        self.feedback_message = f"gave up: {why}"

    def _now(self) -> float:
        if self._clock is None:
            raise RunnerError(f"recover {self.name!r} ticked before setup")
        return self._clock.now()


class RecoverKind(NodeKind[RecoverSpec]):
    """``recover: {attempts: N}`` with ``name:``, ``child:`` and ``on:``."""

    name = RecoverSpec.kind
    keys = ("recover", "name", "child", "on")
    spec_type = RecoverSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> RecoverSpec:
        """Parse the node (see :meth:`NodeKind.parse`)."""
        settings = parse_settings(
            raw, ctx, kind=self.name, cls=RecoverSettings, example="{attempts: 2}"
        )
        name = ctx.name(raw, "name", default=self.name)
        child = parse_child(
            raw, ctx, kind=self.name, name=name, role="the node to try first"
        )
        branches = self._branches(raw, ctx, name)
        nodes = unique_names([child, *(b.node for b in branches)])
        return RecoverSpec(
            name=name,
            settings=settings,
            child=nodes[0],
            branches=tuple(
                dataclasses.replace(b, node=n)
                for b, n in zip(branches, nodes[1:], strict=True)
            ),
            where=ctx.where,
        )

    def build(self, spec: RecoverSpec, builder: BuildContext) -> Behaviour:
        """Build the child and the branches (see :meth:`NodeKind.build`)."""
        behaviour: Behaviour = Recover(
            spec.name,
            builder.build(spec.child),
            [(b.reasons, builder.build(b.node)) for b in spec.branches],
            spec.settings.attempts,
        )
        return behaviour

    def _branches(
        self, raw: Mapping[str, Any], ctx: ParseContext, name: str
    ) -> list[RecoveryBranchSpec]:
        entries = raw.get("on")
        line = line_of(raw, ("on",)) or ctx.where.line
        if not isinstance(entries, Sequence) or isinstance(entries, str) or not entries:
            raise TreeKeyError(
                f"recover {name!r} needs on: with at least one recovery branch",
                name="on",
                source=ctx.source,
                line=line,
                choices=BRANCH_KEYS,
                fix="Add on: [{failed_with: [reason, ...], do: {...}}]",
            )
        branches: list[RecoveryBranchSpec] = []
        answered: dict[FailureReason, int] = {}
        for index, entry in enumerate(entries):
            entry_line = line_of(entries, (index,)) or line
            if not isinstance(entry, Mapping):
                raise TreeValueError(
                    f"each entry of on: of recover {name!r} is a mapping, "
                    f"got {entry!r}",
                    name="on",
                    source=ctx.source,
                    line=entry_line,
                    choices=BRANCH_KEYS,
                )
            check_keys(
                entry,
                BRANCH_KEYS,
                what=f"a recovery branch of recover {name!r}",
                source=ctx.source,
                line=entry_line,
            )
            for key in ("failed_with", "do"):
                if key not in entry:
                    raise TreeKeyError(
                        f"a recovery branch of recover {name!r} needs {key}:",
                        name=key,
                        source=ctx.source,
                        line=entry_line,
                        choices=BRANCH_KEYS,
                        fix=f"Add {key}:",
                    )
            sub = dataclasses.replace(
                ctx, where=Location(source=ctx.source, line=entry_line)
            )
            reasons = parse_reasons(entry, "failed_with", sub)
            for reason in reasons:
                if reason in answered:
                    raise TreeValueError(
                        f"failure reason {reason.value!r} is answered by two "
                        f"branches of recover {name!r} (entries {answered[reason]} "
                        f"and {index + 1})",
                        name=reason.value,
                        source=ctx.source,
                        line=line_of(entry, ("failed_with",)) or entry_line,
                        fix="Give each reason one branch (the first would always win)",
                    )
                answered[reason] = index + 1
            node = ctx.node(entry["do"], line_of(entry, ("do",)) or entry_line)
            if "name" in entry:
                node = dataclasses.replace(
                    node, name=ctx.name(entry, "name", default=None)
                )
            branches.append(
                RecoveryBranchSpec(
                    reasons=reasons,
                    node=node,
                    where=Location(source=ctx.source, line=entry_line),
                )
            )
        return branches
