"""The YAML task-tree language: files to frozen specs to py_trees behaviours.

``loader`` (:func:`load_tree`: read, include, substitute, validate), ``nodes`` (one
module per node kind: its spec, parse and build; the registry of node kinds),
``spec`` (the tree spec and the walk over its nodes), ``args`` (tree arguments),
``registry`` (skills by name), ``builder`` (:func:`build_tree`), ``decorators``
(sim-time decorators), ``failures`` (the typed failure of a finished tree). The
format: docs/trees.md.
"""

from executive.trees.args import (
    ARG_NAME_PATTERN,
    plain_scalar,
    substitute,
    substitute_deep,
)
from executive.trees.builder import (
    build_tree,
    failure_is_success,
    inverter,
    oneshot,
    repeat,
    retry,
    timeout,
    until_success,
)
from executive.trees.decorators import (
    SimTimeout,
)
from executive.trees.failures import (
    failure_chain,
    find_failure,
    fresh_failures,
    typed_failure,
)
from executive.trees.loader import (
    NODE_KINDS,
    TREE_KEYS,
    load_tree,
    validate_data_flow,
)
from executive.trees.nodes import (
    BUILTIN_NODE_KINDS,
    BuildContext,
    NodeKind,
    NodeKinds,
    ParseContext,
    node_kinds,
)
from executive.trees.registry import (
    SKILL_NAME_PATTERN,
    SkillRegistry,
    default_registry,
)
from executive.trees.spec import (
    NAME_PATTERN,
    ArgValue,
    DecoratorKind,
    DecoratorSettings,
    DecoratorSpec,
    Location,
    NodeSpec,
    NoSettings,
    ParallelPolicyKind,
    ParallelSpec,
    RepeatSettings,
    RetrySettings,
    SelectorSpec,
    SequenceSpec,
    SkillSpec,
    TimeoutSettings,
    TreeSpec,
    children_of,
    iter_nodes,
)
from executive.trees.success import (
    SUCCESS_CRITERIA,
    Held,
    Placed,
    SuccessCriterion,
    Thresholds,
    TrialFacts,
)

__all__ = (
    "ARG_NAME_PATTERN",
    "BUILTIN_NODE_KINDS",
    "NAME_PATTERN",
    "NODE_KINDS",
    "SKILL_NAME_PATTERN",
    "SUCCESS_CRITERIA",
    "TREE_KEYS",
    "ArgValue",
    "BuildContext",
    "DecoratorKind",
    "DecoratorSettings",
    "DecoratorSpec",
    "Held",
    "Location",
    "NoSettings",
    "NodeKind",
    "NodeKinds",
    "NodeSpec",
    "ParallelPolicyKind",
    "ParallelSpec",
    "ParseContext",
    "Placed",
    "RepeatSettings",
    "RetrySettings",
    "SelectorSpec",
    "SequenceSpec",
    "SimTimeout",
    "SkillRegistry",
    "SkillSpec",
    "SuccessCriterion",
    "Thresholds",
    "TimeoutSettings",
    "TreeSpec",
    "TrialFacts",
    "build_tree",
    "children_of",
    "default_registry",
    "failure_chain",
    "failure_is_success",
    "find_failure",
    "fresh_failures",
    "inverter",
    "iter_nodes",
    "load_tree",
    "node_kinds",
    "oneshot",
    "plain_scalar",
    "repeat",
    "retry",
    "substitute",
    "substitute_deep",
    "timeout",
    "typed_failure",
    "until_success",
    "validate_data_flow",
)
