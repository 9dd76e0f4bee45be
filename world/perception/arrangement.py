"""Scenes with several objects, for identification and for learning appearances.

:func:`world.build_scene` puts one object on the table. :func:`build_arrangement`
starts from its uncompiled model (:func:`world.scene.compose.compose_spec`) and adds
more objects as free bodies, built from their object files the same way
(:func:`world.scene.compose.add_object`: one geom per primitive, the file's colour,
friction and contact settings).
The first object is the Sim's own (``Scene.obj``); every object starts parked on
the floor behind the robot, out of the head camera's view, and
:func:`arrange_objects` puts the chosen ones on the table.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from world.errors import WorldConfigError
from world.robot.spec import RobotSpec, load_robot_spec
from world.scene.compose import Scene, add_object, compose_spec, table_pose
from world.scene.objects import ObjectSpec, load_object_spec
from world.scene.placement import ObjectPlacement, placement_pose
from world.scene.shapes import expand_shape, lowest_point_m
from world.scene.spec import SceneSpec, load_scene_spec
from world.sim import Sim

__all__ = ("Arrangement", "arrange_objects", "build_arrangement", "parking_pose")

#: Where parked objects wait: on the floor this far behind the robot's start [m],
#: spaced along y so that they do not touch.
_PARK_X_M = -3.0
_PARK_SPACING_M = 0.4


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Arrangement:
    """A compiled scene with several objects.

    Attributes:
        scene: the compiled scene (``scene.obj`` is the first object); build a
            :class:`world.Sim` from it.
        objects: every object, the first being ``scene.obj``.
    """

    scene: Scene
    objects: tuple[ObjectSpec, ...]

    @property
    def object_ids(self) -> tuple[str, ...]:
        """The objects' names, in order."""
        return tuple(o.name for o in self.objects)


def parking_pose(index: int, obj: ObjectSpec) -> tuple[list[float], list[float]]:
    """Position and quaternion (w, x, y, z) of the ``index``-th parked object."""
    bottom = lowest_point_m(expand_shape(obj.shape))
    return [_PARK_X_M, _PARK_SPACING_M * index, -bottom + 0.001], [1.0, 0.0, 0.0, 0.0]


def build_arrangement(
    scene: str | Path | SceneSpec,
    objects: Sequence[str | Path | ObjectSpec],
    robot: str | Path | RobotSpec = "hsrb",
) -> Arrangement:
    """Compose a scene with every object in ``objects`` (all parked).

    Args:
        scene: scene name, path or spec.
        objects: object names, paths or specs; at least one, names unique.
        robot: robot name, path or spec.

    Returns:
        The compiled arrangement.

    Raises:
        WorldConfigError: no objects, a repeated name, or MuJoCo rejects the model.
        UnknownNameError: an unknown scene, object or robot name.
    """
    scene_spec = scene if isinstance(scene, SceneSpec) else load_scene_spec(scene)
    robot_spec = robot if isinstance(robot, RobotSpec) else load_robot_spec(robot)
    specs = tuple(
        o if isinstance(o, ObjectSpec) else load_object_spec(o) for o in objects
    )
    names = [o.name for o in specs]
    if not specs or len(set(names)) != len(names):
        raise WorldConfigError(
            f"an arrangement needs one or more distinct objects, got {names}",
            fix="List each object once",
        )
    spec, sensors = compose_spec(scene_spec, specs[0], robot_spec)
    first = spec.body(specs[0].name)
    pos, quat = parking_pose(0, specs[0])
    first.pos, first.quat = pos, quat
    for index, obj in enumerate(specs[1:], start=1):
        add_object(spec, scene_spec, obj, pos=parking_pose(index, obj)[0])
    try:
        model = spec.compile()
    except ValueError as exc:
        raise WorldConfigError(
            f"MuJoCo rejected the arrangement {names} in {scene_spec.name!r}: {exc}"
        ) from exc
    compiled = Scene(
        model=model,
        scene=scene_spec,
        obj=specs[0],
        robot=robot_spec,
        object_body=specs[0].name,
        table_body="table",
        overview_camera="overview",
        table_top_z_m=scene_spec.table.top_height_m,
        T_world_table=table_pose(scene_spec),
        object_bottom_m=lowest_point_m(expand_shape(specs[0].shape)),
        sensors=sensors,
    )
    return Arrangement(scene=compiled, objects=specs)


def arrange_objects(
    sim: Sim,
    arrangement: Arrangement,
    placements: Mapping[str, ObjectPlacement],
) -> None:
    """Put the named objects on the table and park all the others.

    Objects are put at rest on the top (no drop) and the state is recomputed
    (``mj_forward``); advance the sim to let them settle. Call after
    :meth:`world.Sim.reset`, which puts the first object on the table itself.

    Args:
        sim: a Sim of ``arrangement.scene``.
        arrangement: its arrangement.
        placements: table-frame placements by object name.

    Raises:
        WorldConfigError: a name that is not in the arrangement.
    """
    unknown = sorted(set(placements) - set(arrangement.object_ids))
    if unknown:
        raise WorldConfigError(
            f"objects {unknown} are not in the arrangement {arrangement.object_ids}"
        )
    scene = arrangement.scene
    data = sim.data
    for index, obj in enumerate(arrangement.objects):
        placement = placements.get(obj.name)
        bottom = lowest_point_m(expand_shape(obj.shape))
        if placement is None:
            pos, quat = (np.asarray(v) for v in parking_pose(index, obj))
        else:
            pos, quat = placement_pose(
                placement, scene.scene, scene.T_world_table, bottom
            )
            pos[2] -= scene.scene.placement.drop_height_m
        joint = f"{obj.name}_joint"
        q, v = sim.index.qpos_adr(joint), sim.index.qvel_adr(joint)
        data.qpos[q : q + 3] = pos
        data.qpos[q + 3 : q + 7] = quat
        data.qvel[v : v + 6] = 0.0
    sim.forward()
