"""Injected faults: what each one changes, its record form, its bad values."""

from __future__ import annotations

import json

import numpy as np
import pytest

from executive.trial import Faults
from executive.trial.faults import fault_observers, faulty_placement
from world.perception import PerceptionFaults
from world.perception.detection import Detection


def test_faults_round_trip_and_old_records_read_as_off() -> None:
    faults = Faults(
        pose_offset_m=(0.0, 0.1, 0.0),
        pose_offset_detections=1,
        object_y_m=0.5,
        pull_N=30.0,
        pull_s=0.4,
        pull_delay_s=2.0,
        slippery=0.1,
    )
    data = json.loads(json.dumps(faults.to_json()))
    assert Faults.from_json(data) == faults
    old = {"pose_offset_m": [0.0, 0.0, 0.0], "empty_table": False}
    assert Faults.from_json(old) == Faults()
    # the faults that are off are not written: earlier records compare as before
    assert Faults().to_json() == old
    assert faults.any and faults.pulls and not Faults().any


@pytest.mark.parametrize(
    "kwargs",
    [
        {"pose_offset_detections": -1},
        {"pull_N": -1.0},
        {"pull_s": 0.0},
        {"slippery": 0.0},
        {"slippery": 1.5},
        {"empty_table": True, "object_y_m": 0.3},
    ],
)
def test_bad_fault_values_are_refused(kwargs: dict[str, object]) -> None:
    with pytest.raises(ValueError):
        Faults(**kwargs)  # type: ignore[arg-type]


def test_set_aside_object_and_observers() -> None:
    placement = faulty_placement(Faults(object_y_m=-0.4))
    assert placement is not None
    assert (placement.x_from_near_edge_m, placement.y_m) == (0.15, -0.4)
    assert faulty_placement(Faults()) is None
    assert fault_observers(None, Faults()) == []  # type: ignore[arg-type]


@pytest.fixture
def detection() -> Detection:
    from tests.skills.test_approach import _seen

    return _seen((0.06, 0.06, 0.1))


def test_only_the_first_detections_are_offset(detection: Detection) -> None:
    faults = PerceptionFaults(pose_offset_m=(0.0, 0.2, 0.0), offset_detections=2)
    shifted = [faults.apply(detection) for _ in range(3)]
    dy = [float(d.position_world[1] - detection.position_world[1]) for d in shifted]
    assert dy == pytest.approx([0.2, 0.2, 0.0])
    every = PerceptionFaults(pose_offset_m=(0.0, 0.2, 0.0))
    assert all(
        np.allclose(
            every.apply(detection).position_world[1], detection.position_world[1] + 0.2
        )
        for _ in range(3)
    )
