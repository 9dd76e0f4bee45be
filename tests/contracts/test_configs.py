"""Every file in configs/ loads with its loader, builds, and names only what exists.

STYLE principle 19: the loop is over the files on disk, so a new config is checked
the moment it is added, and a file no loader claims fails
:func:`test_every_file_is_checked`.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np
import pytest

from common import REPO_ROOT, configs_dir, load_yaml
from executive.campaign import load_campaign, resolve_task
from executive.runner import SimClock, preorder
from executive.trees.builder import build_tree
from executive.trees.loader import load_tree
from executive.trees.registry import default_registry
from executive.trees.spec import SkillSpec, iter_nodes
from executive.trial.rig import Rig, cached_rig
from primitives import (
    PrimitiveLibrary,
    default_library_path,
    load_demonstration,
    load_primitive,
)
from skills.context import SkillContext
from skills.skill import Skill
from world import (
    HSRB_MJCF,
    Sim,
    available_objects,
    available_scenes,
    load_object_spec,
    load_robot_spec,
    load_scene_spec,
)
from world.demonstrator.spec import load_demo_spec
from world.referee import Referee

CONFIGS = configs_dir()
#: Which files each loader claims, as globs under configs/ (test_every_file_is_checked).
CLAIMS = {
    "tasks": ("tasks/*.yaml", "tasks/recoveries/*.yaml"),
    "scenes": ("scenes/*.yaml",),
    "objects": ("objects/*.yaml",),
    "robots": ("robots/*.yaml",),
    "primitives": ("primitives/*.yaml",),
    "demos": ("demos/*.yaml", "demos/**/*.csv"),
    "campaigns": ("campaigns/*.yaml",),
    "approaches": ("approaches/*.yaml",),
    "perception": ("perception/*.yaml",),
}
#: The room a task with ``move_to`` is set up in (its places are that room's).
ROOM_OF_TASK = {"fetch.yaml": "kitchen", "tidy_table.yaml": "living_room"}
#: A placed object rests on the table top: its lowest point within this of the
#: top after the scene's settle time [m] (measured < 1 mm for every object).
REST_TOL_M = 0.003
#: Where it rests, against where the placement put it: settling moves it by a few
#: millimetres, a ball may roll a little (measured < 5 mm) [m].
PLACEMENT_TOL_M = 0.01
#: Seeds every (scene, object) pair is placed with in the fast set; more run slow.
FAST_SEEDS = (0, 1)
SLOW_SEEDS = (2, 3, 4, 5)


def _files(kind: str) -> list[Path]:
    found: set[Path] = set()
    for pattern in CLAIMS[kind]:
        found.update(CONFIGS.glob(pattern))
    return sorted(found)


def _ids(paths: list[Path]) -> list[str]:
    return [str(p.relative_to(CONFIGS)) for p in paths]


def _params(kind: str) -> pytest.MarkDecorator:
    files = _files(kind)
    return pytest.mark.parametrize("path", files, ids=_ids(files))


def test_every_file_is_checked() -> None:
    claimed = {p for kind in CLAIMS for p in _files(kind)}
    on_disk = {p for p in CONFIGS.rglob("*") if p.is_file()}
    unclaimed = sorted(str(p.relative_to(CONFIGS)) for p in on_disk - claimed)
    assert not unclaimed, (
        f"no contract loads {unclaimed}; "
        "add its loader to tests/contracts/test_configs.py"
    )


# ------------------------------------------------------------------- tasks


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    yield cached_rig("dining_table", "noodle_box")


@_params("tasks")
def test_task_loads_builds_and_sets_up(path: Path, rig: Rig) -> None:
    if path.name in ROOM_OF_TASK:
        rig = cached_rig(ROOM_OF_TASK[path.name], "mug")
    registry = default_registry()
    # A recovery subtree runs after a detection (and a grasp): its tree provides
    # the target (and the grip width).
    provided = (
        ("target_pose", "grasp_width") if path.parent.name == "recoveries" else ()
    )
    spec = load_tree(path, registry=registry, provided_keys=provided)
    # Every skill it names exists and its params are that skill's Params.
    leaves = [node for _, node in iter_nodes(spec.root) if isinstance(node, SkillSpec)]
    assert leaves, f"{path} runs no skill"
    for leaf in leaves:
        cls = registry.get(leaf.skill)
        assert isinstance(leaf.params, cls.Params), leaf
    root = build_tree(spec, registry)
    nodes = preorder(root)
    skills = [n for n in nodes if isinstance(n, Skill)]
    assert len(skills) == len(leaves)
    for node, leaf in zip(skills, leaves, strict=True):
        assert type(node) is registry.get(leaf.skill)
        assert node.params == leaf.params
    # setup() checks what a skill needs on the robot (configurations, primitives).
    context = SkillContext(
        clock=SimClock(rig.sim), rng=np.random.default_rng(0), robot=rig.robot
    )
    rig.sim.reset(0)
    for node in nodes:
        node.setup(context=context)


@_params("perception")
def test_appearance_model_knows_every_object(path: Path) -> None:
    from world.perception import AppearanceModel

    model = AppearanceModel.load(path)
    assert set(model.object_ids) == set(available_objects())


# --------------------------------------------------------- scenes, objects


@_params("scenes")
def test_scene_loads(path: Path) -> None:
    spec = load_scene_spec(path)
    assert spec.name == path.stem
    assert path.stem in available_scenes()


@_params("approaches")
def test_approach_loads_and_names_library_primitives(path: Path) -> None:
    from primitives import PrimitiveLibrary
    from skills.approach import load_approach

    spec = load_approach(path)
    library = PrimitiveLibrary.load()
    for name in spec.primitives.values():
        assert {"x", "y", "z"} <= set(library.primitive(name).dims)


@_params("objects")
def test_object_loads(path: Path) -> None:
    spec = load_object_spec(path)
    assert spec.name == path.stem
    assert path.stem in available_objects()


def _check_placements(scene: str, obj: str, seeds: tuple[int, ...]) -> None:
    sim = Sim.load(scene, obj)
    referee = Referee(sim)
    spec = sim.scene.scene
    near_edge_x = spec.table.center_xy_m[0] - spec.table.top_size_m[0] / 2
    region = spec.placement
    placements = set()
    for seed in seeds:
        info = sim.reset(seed)
        p = info.placement
        placements.add(p)
        assert region.x_from_near_edge_m[0] <= p.x_from_near_edge_m
        assert p.x_from_near_edge_m <= region.x_from_near_edge_m[1]
        assert region.y_m[0] <= p.y_m <= region.y_m[1]
        assert info.attempts <= region.max_attempts
        where = referee.object_position_m()
        assert where[0] == pytest.approx(
            near_edge_x + p.x_from_near_edge_m, abs=PLACEMENT_TOL_M
        )
        assert where[1] == pytest.approx(
            spec.table.center_xy_m[1] + p.y_m, abs=PLACEMENT_TOL_M
        )
        assert abs(referee.object_height_m()) < REST_TOL_M, (seed, referee.report())
        assert referee.object_contacts().table
    assert len(placements) == len(seeds), "different seeds, same placement"
    # The same seed places it the same way, to the bit.
    sim.reset(seeds[0])
    qpos = sim.data.qpos.copy()
    sim.reset(seeds[0])
    np.testing.assert_array_equal(sim.data.qpos, qpos)


_SCENES = available_scenes()
_OBJECTS = available_objects()
#: The fast set places every object, each in one scene, so every scene gets
#: several (building a Sim per pair costs ~0.1-0.5 s); the slow set does all pairs.
_FAST_PAIRS = [(_SCENES[i % len(_SCENES)], o) for i, o in enumerate(_OBJECTS)]
_ALL_PAIRS = [(s, o) for s in _SCENES for o in _OBJECTS]


def test_the_fast_placements_cover_every_scene_and_object() -> None:
    assert {s for s, _ in _FAST_PAIRS} == set(_SCENES)
    assert {o for _, o in _FAST_PAIRS} == set(_OBJECTS)


@pytest.mark.parametrize(("scene", "obj"), _FAST_PAIRS)
def test_scene_places_its_object_with_the_seed(scene: str, obj: str) -> None:
    _check_placements(scene, obj, FAST_SEEDS)


@pytest.mark.slow
@pytest.mark.parametrize(("scene", "obj"), _ALL_PAIRS)
def test_every_scene_places_every_object_with_more_seeds(scene: str, obj: str) -> None:
    _check_placements(scene, obj, SLOW_SEEDS)


# ------------------------------------------------------------------ robots


@_params("robots")
def test_robot_loads_and_its_configurations_are_within_the_mjcf(path: Path) -> None:
    spec = load_robot_spec(path)
    model = mujoco.MjModel.from_xml_path(str(HSRB_MJCF))
    joints = {model.joint(i).name: i for i in range(model.njnt)}
    for name in spec.servos:
        assert name in joints, f"servo {name!r} is not a joint of hsrb.xml"
    data = load_yaml(path, what="robot file")
    for name in data["configurations"]:
        for joint, value in spec.configuration(name).items():
            assert joint in joints, f"{name}: {joint!r} is not a joint of hsrb.xml"
            j = model.joint(joint)
            if j.limited:
                lower, upper = model.jnt_range[joints[joint]]
                assert lower <= value <= upper, (
                    f"configuration {name!r}: {joint} = {value} "
                    f"outside [{lower}, {upper}]"
                )


# -------------------------------------------------------------- primitives


def _is_library(path: Path) -> bool:
    return path.resolve() == default_library_path().resolve() or "skills" in (
        load_yaml(path, what="primitive file") or {}
    )


@_params("primitives")
def test_primitive_file_loads(path: Path) -> None:
    if _is_library(path):
        library = PrimitiveLibrary.load(path)
        registry = default_registry()
        for skill in library.skills:
            assert skill in registry, f"library rules for unknown skill {skill!r}"
            for rule in library.rules(skill):
                assert rule.primitive in library.names
        for name in library.names:
            dims = library.primitive(name).subset(("x", "y", "z")).n_dims
            assert dims == 3
        return
    dmp = load_primitive(path)
    assert dmp.n_dims >= 3


def test_the_default_library_is_shipped() -> None:
    assert default_library_path().resolve() in {
        p.resolve() for p in _files("primitives")
    }


# ------------------------------------------------------------------- demos


@_params("demos")
def test_demo_file_loads(path: Path) -> None:
    if path.suffix == ".csv":
        demo = load_demonstration(path)
        assert len(demo.t) >= 2
        return
    spec = load_demo_spec(path)
    assert spec.scene in available_scenes()
    assert spec.object in available_objects()
    load_robot_spec(spec.robot)


# --------------------------------------------------------------- campaigns


@_params("campaigns")
def test_campaign_loads_and_names_what_exists(path: Path) -> None:
    spec = load_campaign(path)
    task = resolve_task(spec, path)
    load_tree(task, registry=default_registry(), args=dict(spec.args))
    for scene in spec.scenes:
        assert scene in available_scenes()
    for obj in spec.objects:
        assert obj in available_objects()


def test_configs_dir_is_the_repository_one() -> None:
    assert CONFIGS.resolve() == (REPO_ROOT / "configs").resolve()
