"""``SceneRecorder``: the simulated world in the recording, as the viewer draws it.

Logged (entity roots of :mod:`executive.recording.blueprint`):

* once, static: every geom of the compiled MuJoCo model as a shape
  (``world/bodies/<body>/<geom>``, :mod:`executive.recording.model_shapes`), at its
  pose in its body's frame; the pose of every body welded to the world (the floor,
  the table, obstacles);
* at every tick, and on through the judge's hold: the pose of every other body
  (``world/bodies/<body>``: the robot's links and the object), the object's true
  pose from the referee (``world/object/true``, a frame with axes, for the analyst),
  and the contacts of the robot and of the object
  (``world/contacts/<kind>/points`` and ``world/contacts/<kind>/forces``, force
  arrows on the robot's side at :data:`CONTACT_ARROW_M_PER_N`,
  :mod:`executive.recording.contacts`);
* while the robot touches its environment (a collision), the same at the finer
  ``fine_period_s`` (the control period): a safety stop acts within one control
  period and the robot may bounce off before the next tick, so at the tick rate
  alone the contact that stopped it would often be missing.

The recorder samples the Sim through a
:class:`executive.recording.sampler.SimSampler`, so the hold after the tree (where
a grasped object slips) is recorded too; the samples are buffered
(:class:`executive.recording.columns.ColumnBuffer`) and written when the recording
closes, when the recorder also detaches from the Sim.
"""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr
from numpy.typing import NDArray

from common.timing import whole_steps
from executive.recording.blueprint import OBJECT_TRUE, WORLD_BODIES, WORLD_CONTACTS
from executive.recording.columns import ColumnBuffer
from executive.recording.contacts import (
    CONTACT_KINDS,
    ContactKind,
    Contacts,
    ContactSorter,
)
from executive.recording.model_shapes import model_shapes, shape_archetype
from executive.recording.run_recording import RunRecording, entity_path
from executive.recording.sampler import SimSampler
from executive.runner import RunResult, RunStart, TickRecord
from world import Sim
from world.referee import Referee
from world.robot.names import ROBOT_ROOT

__all__ = ("CONTACT_ARROW_M_PER_N", "SceneRecorder", "body_entity")

#: Length of a contact force arrow per newton [m/N]: 40 N (the safety stop) is 0.4 m.
CONTACT_ARROW_M_PER_N = 0.01
#: Longest arrow drawn [m]; the label still gives the force.
_MAX_ARROW_M = 0.6
_CONTACT_STYLE: dict[ContactKind, tuple[tuple[int, int, int], bool]] = {
    # colour, show the labels
    "robot_environment": ((230, 30, 30), True),
    "robot_object": ((30, 110, 255), False),
    "object_environment": ((255, 160, 0), False),
}
_TRUE_RGB = (255, 60, 60)


def body_entity(body: str) -> str:
    """Return the entity path of a body's frame.

    Args:
        body: the MuJoCo body name.

    Returns:
        ``"world/bodies/<body>"``, the name escaped.
    """
    return f"{WORLD_BODIES}/{entity_path(body)}"


def _xyzw(wxyz: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([wxyz[1], wxyz[2], wxyz[3], wxyz[0]])


class SceneRecorder:
    """Logs the model's bodies, the object's true pose and the contacts.

    Args:
        recording: where to log; closing it detaches the recorder from the Sim.
        sim: the simulation (model and state are only read).
        referee: ground truth, for the object's true pose.
        fine_period_s: the sample period while the robot touches its environment
            [s] (e.g. the control period); a whole fraction of the tick period,
            else the tick period is used throughout.
    """

    def __init__(
        self,
        recording: RunRecording,
        sim: Sim,
        referee: Referee,
        *,
        fine_period_s: float,
    ) -> None:
        self._rec = recording
        self._sim = sim
        self._referee = referee
        self._fine_period_s = float(fine_period_s)
        self._every = 1
        self._count = 0
        self._touching = False
        model = sim.model
        self._shapes = model_shapes(model)
        self._body_names = {s.body_id: s.body for s in self._shapes}
        welded = {b for b in self._body_names if int(model.body_weldid[b]) == 0}
        self._static = tuple(sorted(welded))
        self._moving = tuple(sorted(set(self._body_names) - welded))
        self._sorter = ContactSorter(
            model,
            robot_bodies=frozenset(sim.index.subtree_body_ids(ROBOT_ROOT)),
            object_bodies=frozenset(sim.index.subtree_body_ids(sim.scene.object_body)),
        )
        self._entities = {b: body_entity(self._body_names[b]) for b in self._moving}
        self._columns = ColumnBuffer(recording)
        self._sampler: SimSampler | None = None
        self._logged_static = False
        recording.add_close_hook(self._close)

    def on_start(self, start: RunStart) -> None:
        """Log the shapes and the fixed bodies once; start sampling at the ticks."""
        if not self._logged_static:
            self._log_static()
            self._logged_static = True
        self._detach()
        tick_s = start.settings.tick_period_s
        every = whole_steps(tick_s, self._fine_period_s)
        period_s = self._fine_period_s if every is not None else tick_s
        self._every, self._count, self._touching = every or 1, 0, False
        self._sampler = SimSampler(self._sim, period_s, self._sample)
        self._sampler.attach()

    def on_tick(self, record: TickRecord) -> None:
        """Nothing: the sampler logs at the tick period (hold included)."""
        del record

    def on_finish(self, result: RunResult) -> None:
        """Nothing: the sampler goes on through the hold until the file closes."""
        del result

    def _detach(self) -> None:
        if self._sampler is not None:
            self._sampler.detach()
            self._sampler = None

    def _close(self) -> None:
        self._detach()
        self._columns.flush()

    def _log_static(self) -> None:
        data = self._sim.data
        for shape in self._shapes:
            entity = f"{body_entity(shape.body)}/{entity_path(shape.name)}"
            self._rec.transform(
                entity, shape.position_m, shape.quaternion_xyzw, static=True
            )
            self._rec.stream.log(entity, shape_archetype(shape), static=True)
        for body in self._static:
            self._rec.transform(
                body_entity(self._body_names[body]),
                data.xpos[body],
                _xyzw(data.xquat[body]),
                static=True,
            )
        self._rec.stream.log(
            OBJECT_TRUE, rr.TransformAxes3D(axis_length=0.08), static=True
        )
        self._rec.points3d(
            f"{OBJECT_TRUE}/origin", [np.zeros(3)], colors=_TRUE_RGB, radii_m=0.008
        )
        for kind in CONTACT_KINDS:
            color, show_labels = _CONTACT_STYLE[kind]
            self._rec.stream.log(
                f"{WORLD_CONTACTS}/{kind}/points",
                rr.Points3D.from_fields(radii=0.006, colors=color),
                static=True,
            )
            self._rec.stream.log(
                f"{WORLD_CONTACTS}/{kind}/forces",
                rr.Arrows3D.from_fields(
                    radii=0.004, colors=color, show_labels=show_labels
                ),
                static=True,
            )

    def _sample(self, time_s: float) -> None:
        data = self._sim.data
        at_tick = self._count % self._every == 0
        self._count += 1
        touching = self._sorter.touches_environment(data)
        # Log the sample after a contact ends too, so the viewer clears it.
        if not (at_tick or touching or self._touching):
            return
        self._touching = touching
        add = self._columns.add
        for body, entity in self._entities.items():
            add(
                entity,
                time_s,
                rr.Transform3D.columns,
                translation=[data.xpos[body]],
                quaternion=[_xyzw(data.xquat[body])],
            )
        T = self._referee.object_pose()
        wxyz = np.zeros(4)
        mujoco.mju_mat2Quat(wxyz, T[:3, :3].ravel())
        add(
            OBJECT_TRUE,
            time_s,
            rr.Transform3D.columns,
            translation=[T[:3, 3]],
            quaternion=[_xyzw(wxyz)],
        )
        for kind, contacts in self._sorter.contacts(data).items():
            self._add_contacts(time_s, kind, contacts)

    def _add_contacts(
        self, time_s: float, kind: ContactKind, contacts: Contacts
    ) -> None:
        arrows = contacts.forces_N * CONTACT_ARROW_M_PER_N
        length = np.linalg.norm(arrows, axis=1, keepdims=True)
        arrows = np.where(
            length > _MAX_ARROW_M,
            arrows * _MAX_ARROW_M / np.maximum(length, 1e-12),
            arrows,
        )
        root = f"{WORLD_CONTACTS}/{kind}"
        self._columns.add(
            f"{root}/points",
            time_s,
            rr.Points3D.columns,
            positions=contacts.positions_m,
        )
        self._columns.add(
            f"{root}/forces",
            time_s,
            rr.Arrows3D.columns,
            vectors=arrows,
            origins=contacts.positions_m,
            labels=list(contacts.labels),
        )
