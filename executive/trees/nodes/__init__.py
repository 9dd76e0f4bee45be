"""Tree node kinds, one module each, and the registry the loader and builder use.

``kind`` (the contract: :class:`NodeKind`, :class:`NodeSpec`, :class:`Location`,
:class:`BuildContext`), ``context`` (:class:`ParseContext`, what a kind's parse
gets), ``registry`` (:data:`BUILTIN_NODE_KINDS`, :func:`node_kinds`),
``composite`` and ``decorator`` (what the composites and the decorators share),
and one module per kind: ``sequence``, ``selector``, ``parallel``, ``retry``,
``timeout``, ``repeat``, ``until_success``, ``inverter``, ``failure_is_success``,
``skill``, ``recover`` and ``failed_with`` (acting on why a node failed; the reasons
they name are parsed in ``reasons``). docs/trees.md, "Adding a node kind", says
how to add one.
"""

from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.decorator import (
    DecoratorKind,
    DecoratorNodeKind,
    DecoratorSettings,
    DecoratorSpec,
    NoSettings,
)
from executive.trees.nodes.failed_with import FailedWith, FailedWithKind, FailedWithSpec
from executive.trees.nodes.failure_is_success import FailureIsSuccessKind
from executive.trees.nodes.inverter import InverterKind
from executive.trees.nodes.kind import (
    NAME_PATTERN,
    BuildContext,
    Location,
    NodeKind,
    NodeKinds,
    NodeSpec,
)
from executive.trees.nodes.parallel import (
    ParallelKind,
    ParallelPolicyKind,
    ParallelSpec,
)
from executive.trees.nodes.recover import (
    Recover,
    RecoverKind,
    RecoverSettings,
    RecoverSpec,
    RecoveryBranchSpec,
)
from executive.trees.nodes.registry import BUILTIN_NODE_KINDS, INCLUDE, node_kinds
from executive.trees.nodes.repeat import RepeatKind, RepeatSettings
from executive.trees.nodes.retry import RetryKind, RetrySettings
from executive.trees.nodes.selector import SelectorKind, SelectorSpec
from executive.trees.nodes.sequence import SequenceKind, SequenceSpec
from executive.trees.nodes.skill import SkillKind, SkillSpec
from executive.trees.nodes.timeout import TimeoutKind, TimeoutSettings
from executive.trees.nodes.until_success import UntilSuccessKind

__all__ = (
    "BUILTIN_NODE_KINDS",
    "INCLUDE",
    "NAME_PATTERN",
    "BuildContext",
    "DecoratorKind",
    "DecoratorNodeKind",
    "DecoratorSettings",
    "DecoratorSpec",
    "FailedWith",
    "FailedWithKind",
    "FailedWithSpec",
    "FailureIsSuccessKind",
    "InverterKind",
    "Location",
    "NoSettings",
    "NodeKind",
    "NodeKinds",
    "NodeSpec",
    "ParallelKind",
    "ParallelPolicyKind",
    "ParallelSpec",
    "ParseContext",
    "Recover",
    "RecoverKind",
    "RecoverSettings",
    "RecoverSpec",
    "RecoveryBranchSpec",
    "RepeatKind",
    "RepeatSettings",
    "RetryKind",
    "RetrySettings",
    "SelectorKind",
    "SelectorSpec",
    "SequenceKind",
    "SequenceSpec",
    "SkillKind",
    "SkillSpec",
    "TimeoutKind",
    "TimeoutSettings",
    "UntilSuccessKind",
    "node_kinds",
)
