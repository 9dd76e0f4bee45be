"""Learning appearances from rendered views of each object standing alone.

For every scene, one :class:`~world.perception.Arrangement` holds all the objects;
for each view one object is put on the table at a placement drawn from the scene's
placement region (the same distribution as the trials), the others stay parked,
the head looks at the table, and the head camera's frame is segmented by
:meth:`Perception.segment <world.perception.Perception.segment>`. The largest
object on the surface is the one placed: that is the label, known because we put
it there, not read from the simulator.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from world.perception.appearance import (
    AppearanceFeatures,
    AppearanceModel,
    appearance_features,
    learn_appearance,
)
from world.perception.arrangement import arrange_objects, build_arrangement
from world.perception.detection import NotDetected
from world.perception.gaze import look_at
from world.perception.perception import Perception
from world.robot.hsr import HSR
from world.robot.kinematics import HSRKinematics
from world.robot.readings import RGBDFrame
from world.scene.objects import ObjectSpec, load_object_spec
from world.scene.placement import sample_placement
from world.scene.spec import SceneSpec, load_scene_spec
from world.sim import Sim

__all__ = ("learn_appearance_from_views", "render_training_views", "table_view_target")

#: Time for the head to reach its look-at angles and the objects to settle [s].
SETTLE_S = 1.0


def table_view_target(scene: SceneSpec) -> np.ndarray:
    """World point the head looks at for a table: the middle of the placement region.

    It is scene knowledge a robot has from its map (where the table is), not a
    measurement of any object.

    Returns:
        (3,) [m], 0.05 m above the table top.
    """
    region = scene.placement
    x = -0.5 * scene.table.top_size_m[0] + 0.5 * sum(region.x_from_near_edge_m)
    y = 0.5 * sum(region.y_m)
    yaw = np.radians(scene.table.yaw_deg)
    c, s = np.cos(yaw), np.sin(yaw)
    cx, cy = scene.table.center_xy_m
    return np.array(
        [cx + c * x - s * y, cy + s * x + c * y, scene.table.top_height_m + 0.05]
    )


def render_training_views(
    scenes: Sequence[str | Path | SceneSpec],
    objects: Sequence[str | Path | ObjectSpec],
    *,
    views_per_object: int,
    seed: int,
) -> Iterator[tuple[str, RGBDFrame]]:
    """Head-camera frames of each object alone on each scene's table.

    Args:
        scenes: scene names, paths or specs.
        objects: object names, paths or specs.
        views_per_object: frames per object and scene.
        seed: seeds the placements.

    Yields:
        ``(object_id, frame)``.
    """
    specs = tuple(
        o if isinstance(o, ObjectSpec) else load_object_spec(o) for o in objects
    )
    kinematics = HSRKinematics()
    rng = np.random.default_rng(seed)
    for scene in scenes:
        scene_spec = scene if isinstance(scene, SceneSpec) else load_scene_spec(scene)
        arrangement = build_arrangement(scene_spec, specs)
        with Sim(arrangement.scene) as sim:
            hsr = HSR(sim)
            target = table_view_target(scene_spec)
            for obj in specs:
                for _ in range(views_per_object):
                    sim.reset(int(rng.integers(2**31)))
                    placement = sample_placement(rng, scene_spec, obj)
                    arrange_objects(sim, arrangement, {obj.name: placement})
                    look_at(hsr, kinematics, target)
                    sim.advance(SETTLE_S)
                    yield obj.name, hsr.rgbd()


def learn_appearance_from_views(
    perception: Perception,
    views: Iterator[tuple[str, RGBDFrame]],
    rng: np.random.Generator,
    *,
    note: str = "",
) -> AppearanceModel:
    """Segment labelled views and average each object's appearance.

    Args:
        perception: segments the frames (its appearance model is not used).
        views: ``(object_id, frame)`` of objects standing alone.
        rng: the RANSAC generator.
        note: stored in the model.

    Returns:
        The model. Views in which nothing was found are left out.
    """
    samples: list[tuple[str, AppearanceFeatures]] = []
    for object_id, frame in views:
        seg = perception.segment(frame, rng=rng)
        if isinstance(seg, NotDetected) or not seg.candidates:
            continue
        c = seg.candidates[0]
        samples.append((object_id, appearance_features(c.rgb, c.box)))
    return learn_appearance(samples, note=note)
