"""The YAML task-tree language: files to frozen specs to py_trees behaviours.

``loader`` (:func:`load_tree`: read, include, substitute, validate), ``spec`` (the
frozen node specs), ``args`` (tree arguments), ``registry`` (skills by name),
``builder`` (:func:`build_tree`), ``decorators`` (sim-time decorators),
``failures`` (the typed failure of a finished tree). The format: docs/trees.md.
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
    SUCCESS_CRITERIA,
    TREE_KEYS,
    load_tree,
    validate_data_flow,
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

__all__ = (
    "ARG_NAME_PATTERN",
    "NAME_PATTERN",
    "NODE_KINDS",
    "SKILL_NAME_PATTERN",
    "SUCCESS_CRITERIA",
    "TREE_KEYS",
    "ArgValue",
    "DecoratorKind",
    "DecoratorSettings",
    "DecoratorSpec",
    "Location",
    "NoSettings",
    "NodeSpec",
    "ParallelPolicyKind",
    "ParallelSpec",
    "RepeatSettings",
    "RetrySettings",
    "SelectorSpec",
    "SequenceSpec",
    "SimTimeout",
    "SkillRegistry",
    "SkillSpec",
    "TimeoutSettings",
    "TreeSpec",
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
