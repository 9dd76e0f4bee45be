"""Tree files: the format parses into specs, and every bad input fails before a tick.

Each error case checks what the user needs to fix it: the error type (a
ConfigError, so ``lucy`` exits 2 without a traceback), the file and line, the
offending name and the valid choices.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import NamedTuple

import pytest

from common.errors import ConfigError, InputError
from executive.errors import (
    EmptyCompositeError,
    IncludeCycleError,
    IncludeNotFoundError,
    SkillParamsError,
    TreeArgumentError,
    TreeError,
    TreeKeyError,
    TreePortError,
    TreeValueError,
    UnknownSkillError,
    UnwrittenKeyError,
)
from executive.trees.loader import NODE_KINDS, load_tree
from executive.trees.spec import (
    DecoratorKind,
    DecoratorSpec,
    ParallelPolicyKind,
    ParallelSpec,
    RetrySettings,
    SelectorSpec,
    SequenceSpec,
    SkillSpec,
    TimeoutSettings,
    iter_nodes,
)
from skills import FailureReason
from tests.executive.stubs import STUBS, ScriptedParams, WaitParams


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


FULL = """
name: full
args:
  object: ~
  wait: 0.5
root:
  sequence: main
  memory: true
  children:
    - retry: {attempts: 3}
      child:
        skill: write
        name: "find_{object}"
        params: {value: 2.0}
        out: {value: "{object}_pose"}
    - timeout: {duration_s: 4.0}
      name: limited
      child: {skill: wait, params: {duration_s: "{wait}"}}
    - skill: read
      in: {value: "{object}_pose"}
    - selector: ~
      memory: false
      children:
        - {skill: scripted, params: {script: [failure], reason: slip}}
        - {skill: scripted}
    - parallel: both
      policy: success_on_selected
      selected: [wait]
      children:
        - {skill: wait, params: {duration_s: 1.0}}
        - {skill: scripted, params: {script: [running]}}
    - include: parts/tail.yaml
      name: tail
      args: {label: "{object}"}
"""

TAIL = """
name: tail
args: {label: ~}
root:
  inverter: ~
  child: {skill: scripted, name: "not_{label}", params: {script: [failure]}}
"""


def test_full_format_parses(tmp_path: Path) -> None:
    path = write(tmp_path, "full.yaml", FULL)
    write(tmp_path, "parts/tail.yaml", TAIL)
    spec = load_tree(path, registry=STUBS, args={"object": "mug"})
    assert spec.name == "full"
    assert dict(spec.args) == {"object": "mug", "wait": 0.5}
    assert spec.files == (path, tmp_path / "parts/tail.yaml")
    root = spec.root
    assert isinstance(root, SequenceSpec) and root.memory is True
    retry, limited, read, selector, both, tail = root.children

    assert isinstance(retry, DecoratorSpec) and retry.kind is DecoratorKind.RETRY
    assert retry.settings == RetrySettings(attempts=3)
    assert isinstance(retry.child, SkillSpec)
    assert retry.child.name == "find_mug"
    assert retry.child.outputs == {"value": "mug_pose"}

    assert isinstance(limited, DecoratorSpec) and limited.name == "limited"
    assert limited.settings == TimeoutSettings(duration_s=4.0)
    assert isinstance(limited.child, SkillSpec)
    # A whole-string "{wait}" keeps the argument's type (float), validated as such.
    assert limited.child.params == WaitParams(duration_s=0.5)

    assert isinstance(read, SkillSpec) and read.inputs == {"value": "mug_pose"}
    assert isinstance(selector, SelectorSpec) and selector.name == "selector"
    # Siblings with one name are numbered so node paths stay unique.
    assert [c.name for c in selector.children] == ["scripted", "scripted#2"]
    first = selector.children[0]
    assert isinstance(first, SkillSpec)
    assert first.params == ScriptedParams(
        script=("failure",), reason=FailureReason.SLIP
    )

    assert isinstance(both, ParallelSpec)
    assert both.policy is ParallelPolicyKind.SUCCESS_ON_SELECTED
    assert both.selected == ("wait",) and both.synchronise is True

    assert isinstance(tail, DecoratorSpec) and tail.name == "tail"
    assert isinstance(tail.child, SkillSpec) and tail.child.name == "not_mug"
    assert tail.where.source == tmp_path / "parts/tail.yaml"
    assert tail.where.line == 4

    paths = [p for p, _ in iter_nodes(root)]
    assert paths[:3] == ["main", "main/retry", "main/retry/find_mug"]
    assert "main/tail/not_mug" in paths


def test_literal_braces_and_embedded_arguments(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "t.yaml",
        """
        name: t
        args: {n: 3}
        root:
          sequence: "s{n}"
          memory: false
          children:
            - {skill: scripted, name: "a{{b}}"}
        """,
    )
    with pytest.raises(TreeValueError, match=r"invalid node name 'a\{b\}'"):
        load_tree(path, registry=STUBS)
    path.write_text(path.read_text().replace('"a{{b}}"', '"n{n}"'))
    spec = load_tree(path, registry=STUBS)
    assert [p for p, _ in iter_nodes(spec.root)] == ["s3", "s3/n3"]


def test_provided_keys_satisfy_readers(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "t.yaml",
        """
        name: t
        root: {skill: read}
        """,
    )
    with pytest.raises(UnwrittenKeyError):
        load_tree(path, registry=STUBS)
    spec = load_tree(path, registry=STUBS, provided_keys=["value"])
    assert isinstance(spec.root, SkillSpec)


# ----------------------------------------------------------------- errors

TREE = "name: t\nroot:\n"


def node(text: str) -> str:
    return TREE + textwrap.indent(textwrap.dedent(text).strip("\n"), "  ") + "\n"


CASES = [
    pytest.param(
        node("skill: detekt"),
        UnknownSkillError,
        3,
        "detekt",
        ("noisy", "read", "scripted", "untyped", "wait", "write"),
        id="unknown-skill",
    ),
    pytest.param(
        node("squence: s\nmemory: true\nchildren: [{skill: write}]"),
        TreeKeyError,
        3,
        "squence",
        NODE_KINDS,
        id="unknown-node-kind",
    ),
    pytest.param(
        node("skill: write\nparms: {value: 1}"),
        TreeKeyError,
        4,
        "parms",
        ("skill", "name", "params", "in", "out"),
        id="unknown-key",
    ),
    pytest.param(
        node("skill: wait\nparams:\n  duration_s: 1.0\n  speed: 2"),
        SkillParamsError,
        6,
        "wait",
        ("duration_s",),
        id="unknown-param",
    ),
    pytest.param(
        node("skill: wait\nparams:\n  duration_s: long"),
        SkillParamsError,
        5,
        "wait",
        (),
        id="ill-typed-param",
    ),
    pytest.param(
        node("skill: wait\nparams: {duration_s: -1}"),
        SkillParamsError,
        4,
        "wait",
        (),
        id="param-out-of-range",
    ),
    pytest.param(
        node("skill: wait"),
        SkillParamsError,
        3,
        "duration_s",
        ("duration_s",),
        id="missing-param",
    ),
    pytest.param(
        node("sequence: s\nchildren: [{skill: write}]"),
        TreeKeyError,
        3,
        "memory",
        ("true", "false"),
        id="memory-not-explicit",
    ),
    pytest.param(
        node("selector: s\nmemory: yes please\nchildren: [{skill: write}]"),
        TreeValueError,
        4,
        "memory",
        ("true", "false"),
        id="memory-not-bool",
    ),
    pytest.param(
        node("sequence: s\nmemory: true\nchildren: []"),
        EmptyCompositeError,
        5,
        "s",
        (),
        id="empty-composite",
    ),
    pytest.param(
        node("selector: s\nmemory: true"),
        EmptyCompositeError,
        3,
        "s",
        (),
        id="composite-without-children-key",
    ),
    pytest.param(
        node("parallel: p\npolicy: success_on_most\nchildren: [{skill: write}]"),
        TreeValueError,
        4,
        "success_on_most",
        ("success_on_all", "success_on_one", "success_on_selected"),
        id="unknown-parallel-policy",
    ),
    pytest.param(
        node("parallel: p\nchildren: [{skill: write}]"),
        TreeKeyError,
        3,
        "policy",
        ("success_on_all", "success_on_one", "success_on_selected"),
        id="parallel-without-policy",
    ),
    pytest.param(
        node(
            "parallel: p\npolicy: success_on_selected\nselected: [writer]\n"
            "children: [{skill: write}, {skill: wait, params: {duration_s: 1}}]"
        ),
        TreeValueError,
        5,
        "writer",
        ("write", "wait"),
        id="selected-not-a-child",
    ),
    pytest.param(
        node("retry: {attempts: 0}\nchild: {skill: write}"),
        TreeValueError,
        3,
        "retry",
        (),
        id="retry-zero-attempts",
    ),
    pytest.param(
        node("timeout: {duration: 3}\nchild: {skill: write}"),
        TreeValueError,
        3,
        "timeout",
        ("duration_s",),
        id="timeout-unknown-setting",
    ),
    pytest.param(
        node("retry: {attempts: 2}"),
        TreeKeyError,
        3,
        "child",
        (),
        id="decorator-without-child",
    ),
    pytest.param(
        node("skill: write\nsequence: s"),
        TreeKeyError,
        4,
        "sequence",
        NODE_KINDS,
        id="two-kinds",
    ),
    pytest.param(
        node("skill: read\nin: {valu: value}"),
        TreePortError,
        4,
        "valu",
        ("value",),
        id="unknown-port",
    ),
    pytest.param(
        node("skill: write\nout: {value: Target-Pose}"),
        TreeValueError,
        4,
        "Target-Pose",
        (),
        id="invalid-blackboard-key",
    ),
    pytest.param(
        node(
            "sequence: s\nmemory: true\nchildren:\n"
            "  - {skill: write, out: {value: pose}}\n"
            "  - {skill: read, in: {value: target_pose}}"
        ),
        UnwrittenKeyError,
        7,
        "target_pose",
        ("failure", "pose"),
        id="unwritten-key",
    ),
    pytest.param(
        node("skill: write\nname: a/b"),
        TreeValueError,
        4,
        "a/b",
        (),
        id="invalid-node-name",
    ),
    pytest.param(
        "name: t\nroots: {skill: write}\n",
        TreeKeyError,
        2,
        "roots",
        ("name", "description", "args", "success", "root"),
        id="unknown-top-level-key",
    ),
    pytest.param(
        "name: t\n",
        TreeKeyError,
        1,
        "root",
        (),
        id="missing-root",
    ),
    pytest.param(
        "name: t\nargs: {object: ~}\nroot: {skill: write, name: '{objekt}'}\n",
        TreeArgumentError,
        3,
        "objekt",
        ("object",),
        id="undeclared-argument",
    ),
]


class Case(NamedTuple):
    text: str
    error: type[TreeError]
    line: int
    name: str
    choices: tuple[str, ...]


@pytest.mark.parametrize(
    "case", [pytest.param(Case(*p.values), id=p.id) for p in CASES]
)
def test_validation_errors(tmp_path: Path, case: Case) -> None:
    text, error, line, name, choices = case
    path = write(tmp_path, "bad.yaml", text)
    with pytest.raises(error) as info:
        load_tree(
            path, registry=STUBS, args={"object": "mug"} if "object" in text else None
        )
    err = info.value
    assert isinstance(err, ConfigError) and isinstance(err, InputError)
    assert err.source == str(path)
    assert err.line == line, str(err)
    assert name in str(err)
    assert err.choices == tuple(choices), str(err)
    message = str(err)
    assert message.startswith(f"{path}:{line}: ")
    assert "\n" not in message
    for choice in choices:
        assert choice in message


def test_missing_include_lists_the_files_there(tmp_path: Path) -> None:
    write(tmp_path, "pick.yaml", "name: pick\nroot: {skill: write}\n")
    path = write(
        tmp_path,
        "main.yaml",
        """
        name: main
        root:
          sequence: s
          memory: true
          children:
            - include: pik.yaml
        """,
    )
    with pytest.raises(IncludeNotFoundError) as info:
        load_tree(path, registry=STUBS)
    err = info.value
    assert (err.source, err.line) == (str(path), 6)
    assert err.path == tmp_path / "pik.yaml"
    assert err.choices == ("main.yaml", "pick.yaml")
    assert "pik.yaml" in str(err)


def test_include_cycle_names_the_chain(tmp_path: Path) -> None:
    a = write(tmp_path, "a.yaml", "name: a\nroot: {include: b.yaml}\n")
    b = write(
        tmp_path,
        "b.yaml",
        "name: b\nroot:\n  sequence: s\n  memory: true\n  children:\n"
        "    - {skill: write}\n    - {include: a.yaml}\n",
    )
    with pytest.raises(IncludeCycleError) as info:
        load_tree(a, registry=STUBS)
    err = info.value
    assert (err.source, err.line) == (str(b), 7)
    assert [p.name for p in err.chain] == ["a.yaml", "b.yaml", "a.yaml"]
    assert "include cycle: a.yaml -> b.yaml -> a.yaml" in str(err)


def test_self_include_is_a_cycle(tmp_path: Path) -> None:
    a = write(tmp_path, "a.yaml", "name: a\nroot: {include: ./a.yaml}\n")
    with pytest.raises(IncludeCycleError, match=r"a\.yaml -> a\.yaml"):
        load_tree(a, registry=STUBS)


def test_include_arguments_are_checked_at_the_include(tmp_path: Path) -> None:
    write(tmp_path, "sub.yaml", "name: sub\nargs: {label: ~}\nroot: {skill: write}\n")
    path = write(
        tmp_path,
        "main.yaml",
        """
        name: main
        root:
          include: sub.yaml
          args:
            lable: x
        """,
    )
    with pytest.raises(TreeArgumentError) as info:
        load_tree(path, registry=STUBS)
    assert (info.value.source, info.value.line) == (str(path), 5)
    assert info.value.choices == ("label",)
    path.write_text("name: main\nroot: {include: sub.yaml}\n")
    with pytest.raises(TreeArgumentError, match="needs argument 'label'") as info:
        load_tree(path, registry=STUBS)
    assert (info.value.source, info.value.line) == (str(path), 2)


def test_root_arguments_are_checked(tmp_path: Path) -> None:
    path = write(
        tmp_path, "t.yaml", "name: t\nargs: {object: ~}\nroot: {skill: write}\n"
    )
    with pytest.raises(TreeArgumentError, match="needs argument 'object'") as info:
        load_tree(path, registry=STUBS)
    assert "--object" in str(info.value)
    with pytest.raises(TreeArgumentError, match="no argument 'colour'") as info:
        load_tree(path, registry=STUBS, args={"object": "mug", "colour": "red"})
    assert info.value.choices == ("object",)


def test_missing_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="task tree not found"):
        load_tree(tmp_path / "none.yaml", registry=STUBS)
    path = write(tmp_path, "list.yaml", "- a\n- b\n")
    with pytest.raises(TreeValueError, match="must be a mapping"):
        load_tree(path, registry=STUBS)


def test_success_criterion_defaults_to_held_and_is_validated(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    leaf = "root: {skill: write}\n"
    path.write_text("name: t\n" + leaf)
    assert load_tree(path, registry=STUBS).success.name == "held"
    path.write_text("name: t\nsuccess: placed\n" + leaf)
    assert load_tree(path, registry=STUBS).success.name == "placed"
    path.write_text("name: t\nsuccess: lifted\n" + leaf)
    with pytest.raises(TreeValueError) as info:
        load_tree(path, registry=STUBS)
    assert info.value.line == 2
    assert info.value.choices == ("held", "placed", "fetched", "tidied")
