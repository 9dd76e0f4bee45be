"""The run's failure is the deepest typed failure on the failed chain.

Failures recovered by a retry or a selector are seen (``failures_seen``) but never
become the run's failure; untyped failures surface as ``unspecified``.
"""

from __future__ import annotations

from pathlib import Path

import py_trees
from py_trees.common import Status

from executive.trees.failures import failure_chain, find_failure
from skills import FailureReason
from tests.executive.helpers import run_tree, write_tree


def test_a_failed_leaf_reason_reaches_the_result(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          sequence: task
          memory: true
          children:
            - {skill: scripted, name: detect}
            - {skill: scripted, name: grasp, params: {script: [running, failure]}}
            - {skill: scripted, name: retreat}
        """,
    )
    result = run_tree(path)
    # tick 1 (t 0.0): task R, [S, R, I]
    # tick 2 (t 0.1): task F, [S, F, I]
    assert result.status == Status.FAILURE
    assert result.failure is not None
    assert result.failure.reason is FailureReason.MISSED_GRASP
    assert result.failure.node == "task/grasp"
    assert result.failure.sim_time_s == 0.1
    assert result.failures_seen == (result.failure,)


def test_failure_recovered_by_retry_is_not_the_run_failure(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          retry: {attempts: 3}
          child: {skill: scripted, name: grasp, params: {script: [failure, success]}}
        """,
    )
    result = run_tree(path)
    # tick 1: retry R, [F]; tick 2: retry S, [S]
    assert result.status == Status.SUCCESS
    assert result.failure is None
    assert [f.reason for f in result.failures_seen] == [FailureReason.MISSED_GRASP]
    assert result.failures_seen[0].sim_time_s == 0.0


def test_retry_that_gives_up_reports_the_last_attempt(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          retry: {attempts: 2}
          child: {skill: scripted, name: grasp, params: {script: [failure]}}
        """,
    )
    result = run_tree(path)
    assert result.status == Status.FAILURE
    assert result.failure is not None
    assert result.failure.node == "retry/grasp"
    assert result.failure.sim_time_s == 0.1
    assert len(result.failures_seen) == 2


def test_selector_fallback(tmp_path: Path) -> None:
    text = """
        name: t
        root:
          selector: grasp
          memory: true
          children:
            - skill: scripted
              name: sideways
              params: {script: [failure], reason: slip}
            - {skill: scripted, name: top_down, params: {script: [running, LAST]}}
        """
    recovered = run_tree(write_tree(tmp_path, text.replace("LAST", "success")))
    assert recovered.status == Status.SUCCESS and recovered.failure is None
    assert [f.node for f in recovered.failures_seen] == ["grasp/sideways"]

    both = run_tree(write_tree(tmp_path, text.replace("LAST", "failure")))
    # tick 1: grasp R, [F, R]; tick 2: grasp F, [I, F]   (memory: sideways reset)
    assert both.failure is not None
    assert both.failure.node == "grasp/top_down"
    assert both.failure.reason is FailureReason.MISSED_GRASP
    assert [f.node for f in both.failures_seen] == ["grasp/sideways", "grasp/top_down"]


def test_timeout_is_a_typed_failure_at_the_decorator(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          sequence: task
          memory: true
          children:
            - timeout: {duration_s: 0.3}
              name: grasp_limit
              child: {skill: wait, name: grasp, params: {duration_s: 5.0}}
        """,
    )
    result = run_tree(path)
    # t 0.0, 0.1, 0.2: grasp_limit R, [R]; t 0.3: grasp_limit F, [I]
    assert result.failure is not None
    assert result.failure.reason is FailureReason.TIMEOUT
    assert result.failure.node == "task/grasp_limit"
    assert result.failure.sim_time_s == 0.3
    assert "was running 'task/grasp_limit/grasp'" in result.failure.message
    assert not result.budget_exhausted


def test_stale_failure_from_an_earlier_attempt_is_not_reused(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          retry: {attempts: 2}
          child: {skill: untyped, name: flaky}
        """,
    )
    result = run_tree(path)
    # attempt 1 fails typed (slip, t 0.0); attempt 2 fails bare (t 0.1)
    assert result.failure is not None
    assert result.failure.reason is FailureReason.UNSPECIFIED
    assert result.failure.node == "retry/flaky"
    assert [f.reason for f in result.failures_seen] == [FailureReason.SLIP]


def test_untyped_failure_from_an_inverter(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          sequence: task
          memory: true
          children:
            - inverter: ~
              name: not_done
              child: {skill: scripted, name: done}
        """,
    )
    result = run_tree(path)
    assert result.failure is not None
    assert result.failure.reason is FailureReason.UNSPECIFIED
    assert result.failure.node == "task/not_done"
    assert "success -> failure" in result.failure.message


def test_parallel_reports_its_failed_child(tmp_path: Path) -> None:
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          parallel: watch
          policy: success_on_one
          children:
            - {skill: wait, name: move, params: {duration_s: 5.0}}
            - skill: scripted
              name: held
              params: {script: [running, failure], reason: slip}
        """,
    )
    result = run_tree(path)
    assert result.failure is not None
    assert (result.failure.node, result.failure.reason) == (
        "watch/held",
        FailureReason.SLIP,
    )


def test_chain_of_stock_behaviours() -> None:
    leaf = py_trees.behaviours.Failure(name="leaf")
    root = py_trees.composites.Sequence(name="root", memory=False, children=[leaf])
    root.tick_once()
    assert [n.name for n in failure_chain(root)] == ["root", "leaf"]
    failure = find_failure(root, 2.0)
    assert failure is not None
    assert (failure.reason, failure.node, failure.sim_time_s) == (
        FailureReason.UNSPECIFIED,
        "root/leaf",
        2.0,
    )
    assert find_failure(py_trees.behaviours.Success(name="ok"), 0.0) is None


def test_a_condition_after_a_failed_branch_does_not_hide_its_reason(
    tmp_path: Path,
) -> None:
    # tidy_table.yaml's round: the branch that moves an object, then the
    # condition "the look found nothing"; when the branch fails for another
    # reason the condition fails too, without a reason of its own.
    path = write_tree(
        tmp_path,
        """
        name: t
        root:
          selector: one_object
          memory: true
          children:
            - sequence: move_one
              memory: true
              children:
                - {skill: scripted, name: find}
                - {skill: scripted, name: grasp, params: {script: [failure]}}
            - failed_with: [not_detected]
              node: find
              name: table_clear
        """,
    )
    result = run_tree(path)
    assert result.status == Status.FAILURE
    assert result.failure is not None
    assert result.failure.reason is FailureReason.MISSED_GRASP
    assert result.failure.node == "one_object/move_one/grasp"
