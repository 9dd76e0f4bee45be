"""Room scenes: furniture, walls, several objects on named surfaces, places."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from common import ConfigError
from world import Sim
from world.errors import UnknownNameError
from world.referee import Referee
from world.scene.spec import load_scene_spec

ROOMS = ("living_room", "kitchen")


@pytest.fixture(scope="module", params=ROOMS)
def room(request: pytest.FixtureRequest) -> tuple[Sim, Referee]:
    sim = Sim.load(request.param, "mug")
    return sim, Referee(sim)


def test_every_object_rests_on_its_surface_clear_of_the_others(
    room: tuple[Sim, Referee],
) -> None:
    sim, referee = room
    scene = sim.scene
    radius = {scene.object_body: scene.object_radius_m} | {
        o.body: o.radius_m for o in scene.room_objects
    }
    wanted = {scene.object_body: scene.scene.table.name} | {
        o.body: o.entry.on for o in scene.room_objects
    }
    for seed in (1, 2, 3, 4):
        info = sim.reset(seed)
        assert len(info.room_placements) == len(scene.room_objects) >= 2
        states = referee.objects()
        assert [s.body for s in states] == list(wanted)
        for s in states:
            assert s.surface == wanted[s.body], (seed, s)
            assert s.up_z > 0.99
        for i, a in enumerate(states):
            for b in states[i + 1 :]:
                gap = math.dist(a.position_m[:2], b.position_m[:2])
                assert gap >= radius[a.body] + radius[b.body] + 0.02, (seed, a, b)


def test_the_same_seed_places_the_same(room: tuple[Sim, Referee]) -> None:
    sim, referee = room
    sim.reset(7)
    first = [s.position_m for s in referee.objects()]
    sim.reset(8)
    other = [s.position_m for s in referee.objects()]
    sim.reset(7)
    again = [s.position_m for s in referee.objects()]
    np.testing.assert_allclose(first, again, atol=1e-9)
    assert not np.allclose(first, other, atol=1e-3)


def test_the_trial_object_replaces_its_room_entry() -> None:
    # The living room lists the mug, the noodle box and the cup; with the cup as
    # the trial's object the other two are the room's objects.
    sim = Sim.load("living_room", "cup")
    assert sim.scene.object_body == "cup"
    assert [o.body for o in sim.scene.room_objects] == ["mug", "noodle_box"]


def test_each_surface_gives_a_place_in_front_of_its_near_edge() -> None:
    spec = load_scene_spec("living_room")
    places = spec.all_places()
    assert set(places) >= {"start", "coffee_table", "side_table"}
    assert "sofa" not in places  # not a surface
    coffee = places["coffee_table"]
    # The table's near edge at x = 1.2 - 0.275; the base 0.6 m before it.
    assert coffee.x_m == pytest.approx(1.2 - 0.275 - 0.6)
    assert coffee.yaw_deg == pytest.approx(0.0)
    side = places["side_table"]  # turned 90 deg: its near edge faces -y
    assert side.y_m == pytest.approx(1.9 - 0.2 - 0.6)
    assert side.yaw_deg == pytest.approx(90.0)


def test_the_referee_sees_the_base_touch_furniture() -> None:
    sim = Sim.load("living_room", "mug")
    referee = Referee(sim)
    sim.reset(1)
    assert referee.base_contacts == 0
    # Put the base against the armchair's side (x = -0.6 - 0.35 = -0.95).
    sim.set_robot_configuration({"odom_x": -0.95 + 0.21, "odom_y": -1.9})
    sim.advance(0.1)
    assert referee.base_contacts == 1
    assert referee.max_base_contact_force_N > 1.0
    assert referee.max_robot_environment_force_N > 1.0


def test_an_unknown_surface_names_the_line_and_the_surfaces(tmp_path: Path) -> None:
    base = (Path(__file__).parents[2] / "configs/scenes/living_room.yaml").read_text()
    text = base.replace("{object: cup, on: coffee_table", "{object: cup, on: sofa")
    path = tmp_path / "room.yaml"
    path.write_text(text)
    with pytest.raises(UnknownNameError) as info:
        load_scene_spec(path)
    assert "surface 'sofa'" in str(info.value)
    assert set(info.value.choices) == {"coffee_table", "side_table"}
    assert (
        info.value.line
        == text.splitlines().index(
            next(line for line in text.splitlines() if "on: sofa" in line)
        )
        + 1
    )


def test_a_region_off_the_surface_is_refused(tmp_path: Path) -> None:
    base = (Path(__file__).parents[2] / "configs/scenes/living_room.yaml").read_text()
    text = base.replace(
        "{object: cup, on: coffee_table, x_from_near_edge_m: [0.08, 0.30]",
        "{object: cup, on: coffee_table, x_from_near_edge_m: [0.08, 0.70]",
    )
    path = tmp_path / "room.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"objects\[2\].x_from_near_edge_m"):
        load_scene_spec(path)


def test_names_must_be_unique(tmp_path: Path) -> None:
    base = (Path(__file__).parents[2] / "configs/scenes/living_room.yaml").read_text()
    path = tmp_path / "room.yaml"
    path.write_text(base.replace("name: armchair", "name: sofa"))
    with pytest.raises(ConfigError, match="unique"):
        load_scene_spec(path)
