"""The robot's grip watch while it holds still for the referee's hold check."""

from __future__ import annotations

from pathlib import Path

import pytest

from common import configs_dir
from executive.trial import TrialRequest, run_trial
from executive.trial.grip_watch import HOLD_NODE

GRASP = configs_dir() / "tasks" / "grasp.yaml"


@pytest.mark.ci_scenario
def test_a_drop_after_the_tree_is_the_slip_the_robot_reports(tmp_path: Path) -> None:
    # The baseline tree ends at object_held, one tick after the retreat: the
    # dining table's light ball (seed 105) is in the gripper then and leaves it
    # in the referee's hold check (a false success in table1_lucy). The robot
    # senses the gripper close and reports the slip.
    rrd = tmp_path / "trial.rrd"
    record = run_trial(
        TrialRequest(
            task=GRASP, scene="dining_table", object="light_ball", seed=105, rrd=rrd
        )
    )
    assert record.referee.reason == "slip", record.referee
    assert record.status == "failure"
    failure = record.failure
    assert failure is not None
    assert (failure.node, failure.reason.value) == (HOLD_NODE, "slip")
    # The ball left the pads: no finger force, the gripper closing on nothing.
    assert failure.message.startswith("after the tree, holding still: finger forces")
    assert record.failures_seen[-1] == failure
    assert failure.sim_time_s > record.sim_time_s  # after the tree ended

    from executive.recording.reader import RecordingReader

    texts = [t.text for t in RecordingReader(rrd).texts("events/robot")]
    assert failure.message in texts


def test_a_grip_that_lasts_is_still_a_success() -> None:
    record = run_trial(
        TrialRequest(task=GRASP, scene="coffee_table", object="noodle_box", seed=101)
    )
    assert record.referee.success, record.referee
    assert record.status == "success", record.failure
