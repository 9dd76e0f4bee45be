"""Failure values, node paths, and the taxonomy document covering every reason."""

from __future__ import annotations

import json
import re
from pathlib import Path

import py_trees

from skills import Failure, FailureReason, node_path
from skills.failure import RecoveryAttempt

DOC = Path(__file__).resolve().parents[2] / "docs" / "failures.md"


def test_node_path_joins_names_from_the_root() -> None:
    leaf = py_trees.behaviours.Success(name="detect")
    retry = py_trees.decorators.Retry(name="retry", child=leaf, num_failures=2)
    py_trees.composites.Sequence(name="grasp", memory=True, children=[retry])
    assert node_path(leaf) == "grasp/retry/detect"
    assert node_path(py_trees.behaviours.Success(name="alone")) == "alone"


def test_failure_json_round_trips() -> None:
    failure = Failure(
        reason=FailureReason.MISSED_GRASP,
        node="grasp/grasp",
        sim_time_s=4.2,
        message="opening 0.001 m",
        facts={"opening_m": 0.001, "phase": "close"},
        attempt=2,
    )
    data = json.loads(json.dumps(failure.as_json()))
    assert data == {
        "reason": "missed_grasp",
        "node": "grasp/grasp",
        "sim_time": 4.2,
        "message": "opening 0.001 m",
        "facts": {"opening_m": 0.001, "phase": "close"},
        "attempt": 2,
    }
    assert Failure.from_json(data) == failure
    # a record written before facts and attempts were kept still reads
    old = {k: data[k] for k in ("reason", "node", "sim_time", "message")}
    assert Failure.from_json(old).attempt == 1
    assert Failure.from_json(old).facts == {}


def test_a_restated_failure_round_trips_with_its_history() -> None:
    attempt = RecoveryAttempt(
        recover="task/pick",
        attempt=1,
        reason=FailureReason.SLIP,
        failed_node="task/pick/grasp",
        message="lost",
        branch="task/pick/regrasp",
        started_s=3.0,
        ended_s=9.5,
        outcome="failed",
        branch_failure=FailureReason.MISSED_GRASP,
    )
    failure = Failure(
        reason=FailureReason.SLIP,
        node="task/pick/grasp",
        sim_time_s=9.5,
        message="lost [1 recovery spent]",
        history=(attempt,),
    )
    data = json.loads(json.dumps(failure.as_json()))
    assert data["history"][0]["branch_failure"] == "missed_grasp"
    assert Failure.from_json(data) == failure
    assert attempt.duration_s == 6.5


def test_every_reason_is_documented() -> None:
    text = DOC.read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `([a-z_]+)` \|", text, flags=re.MULTILINE))
    assert rows == {reason.value for reason in FailureReason}
