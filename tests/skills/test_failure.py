"""Failure values, node paths, and the taxonomy document covering every reason."""

from __future__ import annotations

import json
import re
from pathlib import Path

import py_trees

from skills import Failure, FailureReason, node_path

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
    )
    data = json.loads(json.dumps(failure.as_json()))
    assert data == {
        "reason": "missed_grasp",
        "node": "grasp/grasp",
        "sim_time": 4.2,
        "message": "opening 0.001 m",
    }
    assert FailureReason(data["reason"]) is FailureReason.MISSED_GRASP


def test_every_reason_is_documented() -> None:
    text = DOC.read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `([a-z_]+)` \|", text, flags=re.MULTILINE))
    assert rows == {reason.value for reason in FailureReason}
