"""Acting on why a skill failed: the failure on the blackboard, failed_with, recover.

Scripted skills on a fake sim (ticks at 0.0, 0.1, 0.2 ... s); the robot trees that
use these constructs run in tests/executive/test_recovery_trees.py.
"""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

from common.errors import ConfigError
from executive.trees.loader import load_tree
from executive.trees.nodes.recover import Recover
from skills import FailureReason
from skills.failure import Failure
from skills.keys import FAILURE
from tests.executive.helpers import run_tree, write_tree
from tests.executive.stubs import STUBS


def test_a_failing_skill_writes_its_failure_to_the_blackboard(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          retry: {attempts: 3}
          child:
            skill: scripted
            name: grasp
            params: {script: [failure, failure, success], reason: slip}
        """,
    )
    result = run_tree(path)
    assert result.status == Status.SUCCESS
    written = py_trees.blackboard.Blackboard.get("/" + FAILURE)
    assert isinstance(written, Failure)
    assert written.reason is FailureReason.SLIP
    assert written.node == "retry/grasp"
    # the second entry of the node failed: the attempt counts entries
    assert written.attempt == 2
    assert written.sim_time_s == pytest.approx(0.1)
    assert [f.attempt for f in result.failures_seen] == [1, 2]


TREE = """
name: t
root:
  recover: {attempts: 2}
  name: pick
  child:
    sequence: first
    memory: true
    children:
      - {skill: scripted, name: detect}
      - skill: scripted
        name: grasp
        params: {script: [failure], reason: FIRST}
  on:
    - failed_with: [missed_grasp, slip]
      name: regrasp
      do: {skill: scripted, name: grasp_again, params: {script: [SECOND]}}
    - failed_with: collision
      do: {skill: scripted, name: back_off, params: {script: [THIRD]}}
"""


def _recover_tree(tmp_path: Path, first: str, second: str, third: str) -> Path:
    text = TREE.replace("FIRST", first).replace("SECOND", second)
    return write_tree(tmp_path, text.replace("THIRD", third))


def test_recover_runs_the_branch_for_the_reason_and_succeeds(tmp_path: Path) -> None:
    path = _recover_tree(tmp_path, "missed_grasp", "running, success", "success")
    result = run_tree(path)
    # t 0.0: detect S, grasp F -> regrasp chosen; t 0.1: R; t 0.2: S
    assert result.status == Status.SUCCESS
    assert result.failure is None
    assert [f.reason for f in result.failures_seen] == [FailureReason.MISSED_GRASP]
    (attempt,) = result.recoveries
    assert attempt.recover == "pick"
    assert attempt.branch == "pick/regrasp"
    assert attempt.reason is FailureReason.MISSED_GRASP
    assert attempt.failed_node == "pick/first/grasp"
    assert attempt.outcome == "helped"
    assert attempt.started_s == pytest.approx(0.0)
    assert attempt.ended_s == pytest.approx(0.2)
    assert attempt.duration_s == pytest.approx(0.2)
    assert "pick/back_off" in result.node_paths
    assert set(result.statuses_of("pick/back_off")) == {Status.INVALID}


def test_recover_answers_a_branch_failure_by_its_own_reason(tmp_path: Path) -> None:
    # grasp misses; the regrasp collides (a scripted collision); back_off helps
    text = TREE.replace("FIRST", "missed_grasp").replace("THIRD", "success")
    text = text.replace(
        "params: {script: [SECOND]}", "params: {script: [failure], reason: collision}"
    )
    result = run_tree(write_tree(tmp_path, text))
    assert result.status == Status.SUCCESS
    assert [(r.branch, r.outcome) for r in result.recoveries] == [
        ("pick/regrasp", "failed"),
        ("pick/back_off", "helped"),
    ]
    assert result.recoveries[0].branch_failure is FailureReason.COLLISION
    assert [r.attempt for r in result.recoveries] == [1, 2]


def test_recover_gives_up_with_the_original_failure_and_history(
    tmp_path: Path,
) -> None:
    path = _recover_tree(tmp_path, "slip", "failure", "success")
    result = run_tree(path)
    # t 0.0 grasp slips -> regrasp; t 0.1 regrasp misses -> regrasp again (2nd
    # and last attempt); t 0.2 it misses again -> give up
    assert result.status == Status.FAILURE
    failure = result.failure
    assert failure is not None
    assert failure.reason is FailureReason.SLIP
    assert failure.node == "pick/first/grasp"
    assert failure.sim_time_s == pytest.approx(0.2)
    assert [h.outcome for h in failure.history] == ["failed", "failed"]
    assert "2 recoveries spent" in failure.message
    # the restatement is not a new failure: slip, then the two missed regrasps
    assert [f.reason for f in result.failures_seen] == [
        FailureReason.SLIP,
        FailureReason.MISSED_GRASP,
        FailureReason.MISSED_GRASP,
    ]


def test_recover_without_a_branch_for_the_reason_fails_at_once(
    tmp_path: Path,
) -> None:
    path = _recover_tree(tmp_path, "not_detected", "success", "success")
    result = run_tree(path)
    assert result.status == Status.FAILURE
    assert result.failure is not None
    assert result.failure.reason is FailureReason.NOT_DETECTED
    assert result.failure.sim_time_s == pytest.approx(0.0)
    # nothing was tried: the run's failure is the original one, as it was
    assert result.failure.node == "pick/first/grasp"
    assert result.failure.history == ()
    assert result.recoveries == ()


def test_recover_sees_a_timeout_through_the_blackboard(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          recover: ~
          child:
            timeout: {duration_s: 0.2}
            child: {skill: wait, params: {duration_s: 5.0}}
          on:
            - failed_with: timeout
              do: {skill: scripted, name: quick}
        """,
    )
    result = run_tree(path)
    assert result.status == Status.SUCCESS
    (attempt,) = result.recoveries
    assert attempt.reason is FailureReason.TIMEOUT
    assert attempt.failed_node == "recover/timeout"


def test_failed_with_branches_a_selector_on_the_latest_reason(tmp_path: Path) -> None:
    def tree(reason: str) -> Path:
        return write_tree(
            tmp_path,
            f"""
            name: t
            root:
              sequence: task
              memory: true
              children:
                - failure_is_success: ~
                  child:
                    skill: scripted
                    name: grasp
                    params: {{script: [failure], reason: {reason}}}
                - selector: after
                  memory: false
                  children:
                    - sequence: on_slip
                      memory: true
                      children:
                        - failed_with: [slip, missed_grasp]
                        - {{skill: scripted, name: regrasp}}
                    - {{skill: scripted, name: give_up, params: {{script: [failure]}}}}
            """,
        )

    slipped = run_tree(tree("slip"))
    assert slipped.status == Status.SUCCESS
    assert Status.SUCCESS in slipped.statuses_of("task/after/on_slip/regrasp")
    collided = run_tree(tree("collision"))
    assert collided.status == Status.FAILURE
    assert set(collided.statuses_of("task/after/on_slip/regrasp")) == {Status.INVALID}


def test_failed_with_before_any_failure_is_false(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          selector: s
          memory: false
          children:
            - failed_with: slip
            - {skill: scripted, name: other}
        """,
    )
    result = run_tree(path)
    assert result.status == Status.SUCCESS
    assert result.statuses_of("s/failed_with") == (Status.FAILURE,)


@pytest.mark.parametrize(
    ("snippet", "message"),
    [
        ("failed_with: [slipp]", "unknown failure reason 'slipp'"),
        ("failed_with: []", "non-empty list"),
        ("failed_with: [slip, slip]", "named twice"),
    ],
)
def test_a_bad_reason_is_a_clear_error(
    tmp_path: Path, snippet: str, message: str
) -> None:
    path = write_tree(
        tmp_path,
        f"""
        name: t
        root:
          selector: s
          memory: false
          children:
            - {snippet}
            - {{skill: scripted}}
        """,
    )
    with pytest.raises(ConfigError) as caught:
        load_tree(path, registry=STUBS)
    text = str(caught.value)
    assert message in text
    assert f"{path}:6" in text
    if "unknown" in message:
        assert "missed_grasp" in text and "did you mean 'slip'" in text.lower()


def test_recover_errors_name_the_line_and_the_choices(tmp_path: Path) -> None:
    base = (
        "name: t\n"
        "root:\n"
        "  recover: {attempts: 2}\n"
        "  child: {skill: scripted}\n"
        "  on:\n"
        "    - failed_with: [slip]\n"
        "      do: {skill: scripted, name: a}\n"
    )
    cases = [
        (
            "answered by two branches",
            ":8:",
            base + "    - failed_with: slip\n      do: {skill: scripted}\n",
        ),
        (
            "greater than or equal to 1",
            ":3:",
            base.replace("attempts: 2", "attempts: 0"),
        ),
        ("unknown key 'dox'", ":7:", base.replace("do: {skill", "dox: {skill")),
        ("needs on:", ":3:", base.split("  on:", maxsplit=1)[0]),
        (
            "unknown failure reason 'colision'",
            ":6:",
            base.replace("[slip]", "[colision]"),
        ),
    ]
    for expected, line, text in cases:
        path = tmp_path / "tree.yaml"
        path.write_text(text)
        with pytest.raises(ConfigError) as caught:
            load_tree(path, registry=STUBS)
        assert expected in str(caught.value), text
        assert f"{path}{line}" in str(caught.value), str(caught.value)


def test_recover_builds_to_its_behaviour_with_the_branches_as_children(
    tmp_path: Path,
) -> None:
    from executive.trees.builder import build_tree

    spec = load_tree(
        _recover_tree(tmp_path, "slip", "success", "success"), registry=STUBS
    )
    root = build_tree(spec, STUBS)
    assert isinstance(root, Recover)
    assert [c.name for c in root.children] == ["first", "regrasp", "back_off"]
