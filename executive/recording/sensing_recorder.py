"""``SensingRecorder``: what the robot itself senses, as plots, at its control rate.

Logged at every whole-body control period (100 Hz: the safety stop's own rate, so
the force peak that stopped the robot is in the plot), on through the judge's hold:

=================================  ==============================================
``plots/forces/wrist``              wrist force-torque sensor force x, y, z and
                                    its norm [N] (``HSR.wrist_wrench``)
``plots/forces/environment``        largest robot-environment contact force [N]
                                    (``HSR.environment_contact_force_N``, what the
                                    safety stop compares)
``plots/forces/safety_stop``        the safety stop's threshold [N], a constant
                                    line (``wholebody.collision_force_N``)
``plots/torque/wrist``              wrist torque x, y, z [N m]
``plots/fingers/force``             left and right finger contact force [N]
``plots/gripper/opening``           gripper opening [m]
``plots/base_velocity/measured``    base velocity vx, vy [m/s], wz [rad/s]
``plots/base_velocity/commanded``   the base driver's command, same units
=================================  ==============================================

Samples are buffered as rows and written, at the end of the run, when the
recording closes and every :data:`_MAX_ROWS` samples, as one column per entity,
which costs far less than one log call per sample.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from executive.recording.blueprint import (
    PLOT_BASE_VELOCITY,
    PLOT_FINGERS,
    PLOT_FORCES,
    PLOT_GRIPPER,
    PLOT_TORQUE,
)
from executive.recording.run_recording import RunRecording
from executive.recording.sampler import SimSampler
from executive.runner import RunResult, RunStart, TickRecord
from world import HSR, Sim
from world.wholebody.params import WholeBodyParams

__all__ = ("SENSING_SERIES", "SensingRecorder")

#: Entity -> legend names (with units) of its series, in sample column order.
SENSING_SERIES: dict[str, tuple[str, ...]] = {
    f"{PLOT_FORCES}/wrist": (
        "wrist fx [N]",
        "wrist fy [N]",
        "wrist fz [N]",
        "wrist |f| [N]",
    ),
    f"{PLOT_FORCES}/environment": ("robot-environment contact [N]",),
    f"{PLOT_FORCES}/safety_stop": ("safety stop threshold [N]",),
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
    f"{PLOT_FORCES}/environment": [(200, 0, 160)],
    f"{PLOT_FORCES}/safety_stop": [(255, 0, 0)],
}
#: Samples held before they are written.
_MAX_ROWS = 2000
#: Columns of one sample row, per entity (slices of the row).
_COLUMNS: tuple[tuple[str, slice], ...] = (
    (f"{PLOT_FORCES}/wrist", slice(0, 4)),
    (f"{PLOT_FORCES}/environment", slice(4, 5)),
    (f"{PLOT_FORCES}/safety_stop", slice(5, 6)),
    (f"{PLOT_TORQUE}/wrist", slice(6, 9)),
    (f"{PLOT_FINGERS}/force", slice(9, 11)),
    (f"{PLOT_GRIPPER}/opening", slice(11, 12)),
    (f"{PLOT_BASE_VELOCITY}/measured", slice(12, 15)),
    (f"{PLOT_BASE_VELOCITY}/commanded", slice(15, 18)),
)


class SensingRecorder:
    """Logs the robot's force, gripper and base sensing at the control rate.

    Args:
        recording: where to log; closing it writes the last samples and detaches
            the recorder from the Sim.
        sim: the simulation (only read).
        hsr: the robot interface the readings come from.
        params: the whole-body server's parameters (its control period and the
            safety stop's ``collision_force_N``).
    """

    def __init__(
        self, recording: RunRecording, sim: Sim, hsr: HSR, params: WholeBodyParams
    ) -> None:
        self._rec = recording
        self._hsr = hsr
        self._threshold_N = float(params.collision_force_N)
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
        row = [
            *(float(f) for f in wrench.force_N),
            float(np.linalg.norm(wrench.force_N)),
            hsr.environment_contact_force_N(),
            self._threshold_N,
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
