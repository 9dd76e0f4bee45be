"""Two runs with the same seed give identical results (STYLE principle 19).

A whole grasp.yaml trial is run on one rig, then another seed, then the first
seed again: the two records agree in everything but the wall times (placement,
status, failure, referee verdict, sim time, ticks, base travel, the planned and
executed grasp-point paths, detections), and the final simulation state is the
same to the bit. The run in between catches state that leaks from one trial on a
rig into the next.
"""

from __future__ import annotations

import numpy as np
import pytest

from common import REPO_ROOT
from executive.trial import TrialRequest, cached_rig, run_trial

TASK = REPO_ROOT / "configs" / "tasks" / "grasp.yaml"
SCENE, OBJECT = "dining_table", "noodle_box"


def _run(seed: int) -> tuple[dict, np.ndarray]:
    rig = cached_rig(SCENE, OBJECT)
    record = run_trial(
        TrialRequest(task=TASK, scene=SCENE, object=OBJECT, seed=seed), rig=rig
    )
    # Everything but the wall times (measured with the wall clock) and the path
    # of the recording.
    comparable = record.comparable()
    assert "wall_time_s" not in comparable and "ticks" in comparable
    state = np.concatenate([rig.sim.data.qpos, rig.sim.data.qvel])
    return comparable, state


def test_the_same_seed_gives_the_same_trial() -> None:
    first, first_state = _run(0)
    other, _ = _run(1)
    again, again_state = _run(0)
    assert other != first, "a different seed should change the trial"
    assert again == first
    np.testing.assert_array_equal(again_state, first_state)
    assert first["ticks"] > 0 and first["paths"], "the records hold a trace"


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["coffee_table", "dining_table_glass_shelf"])
def test_the_same_seed_gives_the_same_trial_on_other_scenes(scene: str) -> None:
    rig = cached_rig(scene, "mug")
    request = TrialRequest(task=TASK, scene=scene, object="mug", seed=2)
    records = []
    for _ in range(2):
        records.append(run_trial(request, rig=rig).comparable())
    assert records[0] == records[1]
