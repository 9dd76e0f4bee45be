"""Rooms, furniture and objects, composed with the robot into one MuJoCo model.

``spec`` (scene files), ``objects`` (object files), ``shapes`` (object shapes as
MuJoCo primitives), ``placement`` (per-trial object placement), ``compose`` (the
scene, the table, the object and the robot as one compiled model).
"""

from world.scene.compose import (
    OBJECT_SOLIMP,
    OBJECT_SOLREF_TIMESTEPS,
    Scene,
    SensorNames,
    build_scene,
    compile_scene,
    compose_spec,
    scene_mjcf,
)
from world.scene.objects import (
    BoxShape,
    CupShape,
    CylinderShape,
    MugShape,
    ObjectPlacementSpec,
    ObjectSpec,
    PartSpec,
    ShapeSpec,
    SphereShape,
    TubeShape,
    available_objects,
    load_object_spec,
)
from world.scene.placement import (
    ObjectPlacement,
    placement_pose,
    sample_placement,
)
from world.scene.shapes import (
    Primitive,
    expand_shape,
    lowest_point_m,
    primitive_volume_m3,
)
from world.scene.spec import (
    LightSpec,
    ObstacleSpec,
    OverviewCameraSpec,
    PhysicsSpec,
    PlacementRegionSpec,
    RenderingSpec,
    RobotStartSpec,
    SceneSpec,
    TableSpec,
    available_scenes,
    load_scene_spec,
)

__all__ = (
    "OBJECT_SOLIMP",
    "OBJECT_SOLREF_TIMESTEPS",
    "BoxShape",
    "CupShape",
    "CylinderShape",
    "LightSpec",
    "MugShape",
    "ObjectPlacement",
    "ObjectPlacementSpec",
    "ObjectSpec",
    "ObstacleSpec",
    "OverviewCameraSpec",
    "PartSpec",
    "PhysicsSpec",
    "PlacementRegionSpec",
    "Primitive",
    "RenderingSpec",
    "RobotStartSpec",
    "Scene",
    "SceneSpec",
    "SensorNames",
    "ShapeSpec",
    "SphereShape",
    "TableSpec",
    "TubeShape",
    "available_objects",
    "available_scenes",
    "build_scene",
    "compile_scene",
    "compose_spec",
    "expand_shape",
    "load_object_spec",
    "load_scene_spec",
    "lowest_point_m",
    "placement_pose",
    "primitive_volume_m3",
    "sample_placement",
    "scene_mjcf",
)
