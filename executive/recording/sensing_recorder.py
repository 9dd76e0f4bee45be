"""``SensingRecorder``: what the robot itself senses, as plots, at its control rate.

Logged at every whole-body control period (100 Hz: the safety stop's own rate, so
the sample that stopped the robot is in the plot), on through the judge's hold:

====================================  ===========================================
``plots/forces/wrist``                 wrist force-torque sensor force x, y, z and
                                       its norm [N] (``HSR.wrist_wrench``)
``plots/forces/true_contact``          the largest robot-furniture contact force
                                       [N], from the referee (ground truth, for
                                       the analyst: the robot does not sense it)
``plots/forces/strong_collision``      the referee's strong-collision line [N]
``plots/safety/arm_lift_effort``       the lift's servo effort [N] and the safety
                                       stop's limit during motions (``.../limit``)
``plots/safety/shoulder_effort``       the shoulder's servo effort [N m] and limit
``plots/safety/bumper``                the base bumper force [N] and limit
``plots/torque/wrist``                 wrist torque x, y, z [N m]
``plots/fingers/force``                left and right finger contact force [N]
``plots/gripper/opening``              gripper opening [m]
``plots/base_velocity/measured``       base velocity vx, vy [m/s], wz [rad/s]
``plots/base_velocity/commanded``      the base driver's command, same units
====================================  ===========================================

The safety limits drawn are those of hand motions and base moves
(``wholebody.safety.moving``); configuration goals have higher ones.

Samples are buffered as rows and written, at the end of the run, when the
recording closes and every :data:`_MAX_ROWS` samples, as one column per entity,
which costs far less than one log call per sample.
"""

from __future__ import annotations

import math

import numpy as np
import rerun as rr

from executive.recording.blueprint import (
    PLOT_BASE_VELOCITY,
    PLOT_FINGERS,
    PLOT_FORCES,
    PLOT_GRIPPER,
    PLOT_SAFETY,
    PLOT_TORQUE,
)
from executive.recording.run_recording import RunRecording
from executive.recording.sampler import SimSampler
from executive.runner import RunResult, RunStart, TickRecord
from world import HSR, Sim
from world.referee import Referee
from world.wholebody.params import WholeBodyParams
from world.wholebody.safety import WATCHED_JOINTS

__all__ = ("SENSING_SERIES", "SensingRecorder")

#: Entity -> legend names (with units) of its series, in sample column order.
SENSING_SERIES: dict[str, tuple[str, ...]] = {
    f"{PLOT_FORCES}/wrist": (
        "wrist fx [N]",
        "wrist fy [N]",
        "wrist fz [N]",
        "wrist |f| [N]",
    ),
    f"{PLOT_FORCES}/true_contact": ("robot-furniture contact, ground truth [N]",),
    f"{PLOT_FORCES}/strong_collision": ("referee's strong collision [N]",),
    f"{PLOT_SAFETY}/arm_lift_effort": ("arm lift effort [N]",),
    f"{PLOT_SAFETY}/arm_lift_effort/limit": ("arm lift limit [N]",),
    f"{PLOT_SAFETY}/shoulder_effort": ("shoulder effort [N m]",),
    f"{PLOT_SAFETY}/shoulder_effort/limit": ("shoulder limit [N m]",),
    f"{PLOT_SAFETY}/bumper": ("base bumper [N]",),
    f"{PLOT_SAFETY}/bumper/limit": ("bumper limit [N]",),
    f"{PLOT_TORQUE}/wrist": ("wrist tx [N m]", "wrist ty [N m]", "wrist tz [N m]"),
    f"{PLOT_FINGERS}/force": ("left finger [N]", "right finger [N]"),
    f"{PLOT_GRIPPER}/opening": ("gripper opening [m]",),
    f"{PLOT_BASE_VELOCITY}/measured": (
        "measured vx [m/s]",
        "measured vy [m/s]",
        "measured wz [rad/s]",
    ),
    f"{PLOT_BASE_VELOCITY}/commanded": (
        "commanded vx [m/s]",
        "commanded vy [m/s]",
        "commanded wz [rad/s]",
    ),
}
_COLORS: dict[str, list[tuple[int, int, int]]] = {
    f"{PLOT_FORCES}/wrist": [
        (230, 80, 80),
        (80, 170, 80),
        (80, 110, 230),
        (40, 40, 40),
    ],
    f"{PLOT_FORCES}/true_contact": [(200, 0, 160)],
    f"{PLOT_FORCES}/strong_collision": [(255, 0, 0)],
    f"{PLOT_SAFETY}/arm_lift_effort/limit": [(255, 0, 0)],
    f"{PLOT_SAFETY}/shoulder_effort/limit": [(255, 0, 0)],
    f"{PLOT_SAFETY}/bumper/limit": [(255, 0, 0)],
}
#: Samples held before they are written.
_MAX_ROWS = 2000


def _columns() -> tuple[tuple[str, slice], ...]:
    """Each entity's columns of a sample row, in the order of SENSING_SERIES."""
    columns, start = [], 0
    for entity, names in SENSING_SERIES.items():
        columns.append((entity, slice(start, start + len(names))))
        start += len(names)
    return tuple(columns)


_COLUMNS = _columns()


class SensingRecorder:
    """Logs the robot's force, gripper and base sensing at the control rate.

    Args:
        recording: where to log; closing it writes the last samples and detaches
            the recorder from the Sim.
        sim: the simulation (only read).
        hsr: the robot interface the readings come from.
        params: the whole-body server's parameters (its control period and the
            safety stop's limits).
        referee: ground truth, for the true contact force beside what the robot
            senses (``None``: that plot stays empty).
        strong_collision_N: the referee's strong-collision threshold [N].
    """

    def __init__(
        self,
        recording: RunRecording,
        sim: Sim,
        hsr: HSR,
        params: WholeBodyParams,
        *,
        referee: Referee | None = None,
        strong_collision_N: float = 40.0,
    ) -> None:
        self._rec = recording
        self._hsr = hsr
        self._referee = referee
        self._strong_N = float(strong_collision_N)
        self._limits = params.safety.moving
        self._sampler = SimSampler(sim, params.period_s, self._sample)
        self._times: list[float] = []
        self._rows: list[list[float]] = []
        self._styled = False
        recording.add_close_hook(self._close)

    def on_start(self, start: RunStart) -> None:
        """Name the series and start sampling."""
        del start
        if not self._styled:
            for entity, names in SENSING_SERIES.items():
                self._rec.series(entity, names, colors=_COLORS.get(entity))
            self._styled = True
        self._sampler.attach()

    def on_tick(self, record: TickRecord) -> None:
        """Nothing: the sampler samples between ticks."""
        del record

    def on_finish(self, result: RunResult) -> None:
        """Write the samples so far (sampling goes on through the hold)."""
        del result
        self._flush()

    def _close(self) -> None:
        self._sampler.detach()
        self._flush()

    def _sample(self, time_s: float) -> None:
        hsr = self._hsr
        wrench = hsr.wrist_wrench()
        fingers = hsr.finger_contact_forces()
        efforts = hsr.joint_efforts(WATCHED_JOINTS)
        lim = self._limits
        truth = (
            math.nan
            if self._referee is None
            else self._referee.robot_environment_force_N()
        )
        row = [
            *(float(f) for f in wrench.force_N),
            float(np.linalg.norm(wrench.force_N)),
            truth,
            self._strong_N,
            abs(efforts[WATCHED_JOINTS[0]]),
            lim.lift_effort_N,
            abs(efforts[WATCHED_JOINTS[1]]),
            lim.flex_effort_Nm,
            hsr.bumper_force_N(),
            lim.bumper_force_N,
            *(float(t) for t in wrench.torque_Nm),
            fingers.left_N,
            fingers.right_N,
            hsr.gripper_width_m(),
            *(float(v) for v in hsr.base_velocity()),
            *(float(v) for v in hsr.base_velocity_command()),
        ]
        self._times.append(time_s)
        self._rows.append(row)
        if len(self._rows) >= _MAX_ROWS:
            self._flush()

    def _flush(self) -> None:
        if not self._rows:
            return
        times, rows = self._times, np.asarray(self._rows)
        self._times, self._rows = [], []
        for entity, columns in _COLUMNS:
            values = rows[:, columns]
            self._rec.send_columns(
                entity,
                times,
                rr.Scalars.columns(scalars=values.ravel()).partition(
                    [values.shape[1]] * len(times)
                ),
            )
