"""Robot, scene and object files: every shipped file loads; bad files name file:line."""

from __future__ import annotations

from pathlib import Path

import pytest

from common import ConfigError, InputError
from world import (
    UnknownNameError,
    available_objects,
    available_scenes,
    load_object_spec,
    load_robot_spec,
    load_scene_spec,
)
from world.errors import WorldConfigError

PAPER_OBJECTS = {
    "noodle_box", "salt_box", "light_ball", "duct_tape", "coffee_cup", "cup", "mug",
    "toy", "e_stop", "sponge", "bowl", "stress_ball", "cookies_box", "shampoo_bottle",
    "pringles_can",
}  # fmt: skip


#: An object file up to its shape's first line (line 4 is "shape:").
HEADER = "name: thing\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape:\n"


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_fifteen_objects_are_shipped_and_load() -> None:
    assert set(available_objects()) == PAPER_OBJECTS
    for name in available_objects():
        assert load_object_spec(name).name == name


def test_both_tables_are_shipped_with_their_heights() -> None:
    assert {"dining_table", "coffee_table"} <= set(available_scenes())
    assert load_scene_spec("dining_table").table.top_height_m == 0.74
    assert load_scene_spec("coffee_table").table.top_height_m == 0.42


def test_robot_file_loads_with_named_configurations() -> None:
    robot = load_robot_spec("hsrb")
    for name in (
        "neutral",
        "go",
        "folded",
        "pregrasp_dining_table",
        "pregrasp_coffee_table",
    ):
        assert "arm_lift_joint" in robot.configuration(name)


@pytest.mark.parametrize(
    ("loader", "kind", "example"),
    [(load_scene_spec, "scene", "dining_table"), (load_object_spec, "object", "mug")],
)
def test_unknown_names_list_the_valid_ones(
    loader: object, kind: str, example: str
) -> None:
    with pytest.raises(UnknownNameError) as info:
        loader("no_such_thing")  # type: ignore[operator]
    assert isinstance(info.value, InputError)
    assert example in info.value.choices
    assert f"unknown {kind} 'no_such_thing'" in str(info.value)


def test_unknown_key_in_an_object_file_names_file_line_and_allowed_keys(
    tmp_path: Path,
) -> None:
    path = _write(
        tmp_path,
        "thing.yaml",
        HEADER + "  box: {size_m: [0.1, 0.1, 0.1]}\ncolour: red\n",
    )
    with pytest.raises(ConfigError) as info:
        load_object_spec(path)
    assert info.value.line == 6
    assert "colour" in info.value.problem
    assert "mass_kg" in info.value.choices and "shape" in info.value.choices
    assert f"{path}:6" in str(info.value)


def test_nested_unknown_key_lists_the_nested_keys(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "thing.yaml",
        HEADER + "  box: {size_m: [0.1, 0.1, 0.1], depth: 2}\n",
    )
    with pytest.raises(ConfigError) as info:
        load_object_spec(path)
    assert info.value.line == 5
    assert info.value.choices == ("size_m",)


@pytest.mark.parametrize(
    ("softness", "key"),
    [
        ("{stiffness_N_per_m: 0.0}", "stiffness_N_per_m"),
        ("{stiffness_N_per_m: 500.0, damping_ratio: 0.0}", "damping_ratio"),
        ("{stiffness_N_per_m: 500.0, solref: [0.02, 1]}", "solref"),
    ],
)
def test_a_bad_softness_names_its_key_and_line(
    tmp_path: Path, softness: str, key: str
) -> None:
    path = _write(
        tmp_path,
        "thing.yaml",
        HEADER + f"  box: {{size_m: [0.1, 0.1, 0.1]}}\nsoftness: {softness}\n",
    )
    with pytest.raises(ConfigError) as info:
        load_object_spec(path)
    assert info.value.line == 6
    assert key in str(info.value)


def test_two_base_shapes_are_rejected(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "thing.yaml",
        HEADER + "  box: {size_m: [0.1, 0.1, 0.1]}\n  sphere: {diameter_m: 0.05}\n",
    )
    with pytest.raises(ConfigError, match="exactly one of box"):
        load_object_spec(path)


def test_unknown_scene_key_names_line(tmp_path: Path) -> None:
    path = _write(
        tmp_path, "room.yaml", "extends: dining_table\ntable:\n  top_height_mm: 700\n"
    )
    with pytest.raises(ConfigError) as info:
        load_scene_spec(path)
    assert info.value.line == 3
    assert "top_height_m" in info.value.choices


def test_a_variation_overrides_only_what_it_names(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "low_dining.yaml",
        "extends: dining_table\nname: low_dining\ntable: {top_height_m: 0.70}\n"
        "obstacles:\n"
        "  - {name: box, size_m: [0.1, 0.1, 0.2], center_xy_m: [0.2, 0.3]}\n",
    )
    spec = load_scene_spec(path)
    base = load_scene_spec("dining_table")
    assert spec.table.top_height_m == 0.70
    assert spec.table.top_size_m == base.table.top_size_m
    assert spec.placement == base.placement
    assert spec.obstacles[0].name == "box"


def test_extends_of_an_unknown_scene_lists_the_scenes(tmp_path: Path) -> None:
    path = _write(tmp_path, "room.yaml", "extends: attic\n")
    with pytest.raises(ConfigError) as info:
        load_scene_spec(path)
    assert "dining_table" in info.value.choices
    assert info.value.line == 1


def test_extends_loop_is_an_error(tmp_path: Path) -> None:
    a = _write(tmp_path, "a.yaml", f"extends: {tmp_path / 'b.yaml'}\n")
    _write(tmp_path, "b.yaml", f"extends: {a}\n")
    with pytest.raises(ConfigError, match="loops back"):
        load_scene_spec(a)


def test_robot_file_with_an_unknown_servo_joint(tmp_path: Path) -> None:
    text = (Path(__file__).parents[2] / "configs/robots/hsrb.yaml").read_text()
    text = text.replace("  wrist_roll_joint: {", "  wrist_spin_joint: {")
    path = _write(tmp_path, "bad_robot.yaml", text)
    with pytest.raises(WorldConfigError) as info:
        load_robot_spec(path)
    assert "wrist_spin_joint" in str(info.value)
    assert info.value.line is not None


def test_unknown_configuration_names_the_choices() -> None:
    with pytest.raises(UnknownNameError) as info:
        load_robot_spec().configuration("pregrasp_kitchen")
    assert "pregrasp_dining_table" in info.value.choices
