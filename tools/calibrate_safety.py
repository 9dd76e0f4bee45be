"""Calibrate the safety stop: what the robot senses, beside the true contact forces.

Runs grasp trials (configs/tasks/grasp.yaml) with a probe that records, every
control period, the senses the safety stop reads (the wrist force's change since
the goal started, the lift and shoulder servo efforts, the bumper) and the
referee's robot-furniture contact force, and prints per goal kind:

* the largest value of each sense while nothing touched the furniture (normal
  motion: the limits must stay above these), and
* the smallest value each sense reached in the first 50 ms of every contact the
  referee saw (table hits: the limits must stay below these to catch them).

    .venv/bin/python tools/calibrate_safety.py [--seeds 101 102 103 104]

The limits themselves are in configs/robots/hsrb.yaml (`wholebody.safety`); the
numbers this printed are in docs/wholebody.md ("Safety stop").
"""

from __future__ import annotations

import argparse
import math
from collections import defaultdict

import numpy as np

from common import REPO_ROOT
from executive.trial import TrialRequest, run_trial
from executive.trial.rig import Rig, cached_rig
from world.wholebody.goals import ArmConfigurationGoal
from world.wholebody.safety import WATCHED_JOINTS, SafetyLimits

CASES = (
    ("dining_table", "noodle_box"),
    ("dining_table", "mug"),
    ("coffee_table", "mug"),
    ("dining_table", "cup"),
    ("dining_table", "light_ball"),
    ("coffee_table", "cookies_box"),
    ("dining_table", "duct_tape"),
    ("dining_table", "bowl"),
)
SENSES = ("wrist change [N]", "lift effort [N]", "shoulder effort [N m]", "bumper [N]")
#: A contact's first moments: what a stop has to catch [s].
ONSET_S = 0.05


class Probe:
    """A controller that records the senses and the true contact force."""

    def __init__(self, rig: Rig) -> None:
        self.rig = rig
        self.period_s = rig.robot.server.period_s
        self.rows: list[tuple[float, str, float, float, float, float, float]] = []
        self._goal: object | None = None
        self._wrist0 = np.zeros(3)
        rig.sim.add_controller(self)

    def update(self, time_s: float) -> None:
        """Record this control period."""
        hsr, server = self.rig.robot.hsr, self.rig.robot.server
        goal = server.goal if server.state.name == "ACTIVE" else None
        if goal is None:
            self._goal: object | None = None
            return
        if goal is not self._goal:
            self._goal, self._wrist0 = goal, hsr.wrist_wrench().force_N.copy()
        change = hsr.wrist_wrench().force_N - self._wrist0
        efforts = hsr.joint_efforts(WATCHED_JOINTS)
        kind = "configuration" if isinstance(goal, ArmConfigurationGoal) else "moving"
        self.rows.append(
            (
                time_s,
                kind,
                math.sqrt(float(change @ change)),
                abs(efforts[WATCHED_JOINTS[0]]),
                abs(efforts[WATCHED_JOINTS[1]]),
                hsr.bumper_force_N(),
                self.rig.referee.robot_environment_force_N(),
            )
        )


def _episodes(rows: list[tuple]) -> list[tuple[str, np.ndarray]]:
    """Each contact the referee saw: its goal kind and each sense's early peak."""
    episodes: list[tuple[str, np.ndarray]] = []
    start = None
    for t, kind, *senses, true_N in rows:
        if true_N <= 0.0:
            start = None
            continue
        if start is None:
            start = t
            episodes.append((kind, np.zeros(len(SENSES))))
        if t - start <= ONSET_S:
            episodes[-1] = (kind, np.maximum(episodes[-1][1], senses))
    return episodes


def main() -> None:
    """Run the trials and print the calibration."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[101, 102, 103, 104])
    args = parser.parse_args()
    normal: dict[str, np.ndarray] = defaultdict(lambda: np.zeros(len(SENSES)))
    hits: list[tuple[str, np.ndarray]] = []
    for scene, obj in CASES:
        for seed in args.seeds:
            rig = cached_rig(scene, obj)
            probe = Probe(rig)
            record = run_trial(
                TrialRequest(
                    task=REPO_ROOT / "configs" / "tasks" / "grasp.yaml",
                    scene=scene,
                    object=obj,
                    seed=seed,
                )
            )
            rig.sim.remove_controller(probe)
            for _t, kind, *senses, true_N in probe.rows:
                if true_N <= 0.0:
                    normal[kind] = np.maximum(normal[kind], senses)
            hits += _episodes(probe.rows)
            print(
                f"{scene}/{obj}/{seed}: robot {record.robot_reason or 'success'}, "
                f"referee {record.referee_reason or 'success'}, true peak "
                f"{record.referee.max_table_force_N:.1f} N",
                flush=True,
            )
    safety = cached_rig(*CASES[0]).robot.server.params.safety
    print("\nlargest sense without robot-furniture contact, per goal kind:")
    for kind in sorted(normal):
        limits = getattr(safety, kind)
        row = ", ".join(
            f"{n} {v:.1f}" for n, v in zip(SENSES, normal[kind], strict=True)
        )
        print(f"  {kind}: {row}")
        print(f"    limits: {_limits(limits)}")
    print(
        f"\n{len(hits)} contacts; each sense's peak in the first "
        f"{ONSET_S * 1e3:.0f} ms:"
    )
    for kind, peaks in hits:
        limits = np.array(_limit_values(getattr(safety, kind)))
        felt = [n for n, p, lim in zip(SENSES, peaks, limits, strict=True) if p > lim]
        row = ", ".join(f"{v:.1f}" for v in peaks)
        print(
            f"  {kind}: {row}  -> {'stops on ' + ', '.join(felt) if felt else 'MISSED'}"
        )


def _limit_values(limits: SafetyLimits) -> tuple[float, float, float, float]:
    return (
        limits.wrist_force_N,
        limits.lift_effort_N,
        limits.flex_effort_Nm,
        limits.bumper_force_N,
    )


def _limits(limits: SafetyLimits) -> str:
    return ", ".join(
        f"{n} {v:.1f}" for n, v in zip(SENSES, _limit_values(limits), strict=True)
    )


if __name__ == "__main__":
    main()
