"""The primitive library: many-to-many selection by context, validated."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from common.errors import InputError
from common.paths import configs_dir
from primitives import (
    DMP,
    DMPStepper,
    LibraryError,
    NoMatchingPrimitiveError,
    PrimitiveContext,
    PrimitiveLibrary,
    UnknownNameError,
    UnsupportedSchemaError,
)

SHIPPED = configs_dir() / "primitives"


@pytest.fixture(scope="module")
def library() -> PrimitiveLibrary:
    return PrimitiveLibrary.load()


def test_shipped_library_chooses_by_surface_class(library: PrimitiveLibrary) -> None:
    coffee = library.select(
        "grasp", PrimitiveContext(surface="low", surface_height_m=0.42)
    )
    dining = library.select(
        "grasp", PrimitiveContext(surface="high", surface_height_m=0.74)
    )
    assert (coffee.name, coffee.rule) == ("grasp_coffee", 0)
    assert (dining.name, dining.rule) == ("grasp_dining", 1)
    assert isinstance(coffee.dmp, DMP) and coffee.skill == "grasp"
    # Unknown surface: the rule testing it does not hold; the default does.
    assert library.select("grasp").name == "grasp_dining"
    assert "surface is low" in library.rules("grasp")[0].describe()


def test_a_surface_rule_is_not_an_unconditional_one(tmp_path: Path) -> None:
    for name in ("sideways_grasp_dining.yaml", "sideways_grasp_coffee.yaml"):
        shutil.copy(SHIPPED / name, tmp_path / name)
    (tmp_path / "library.yaml").write_text(
        "schema_version: 1\n"
        "primitives:\n"
        "  a: {file: sideways_grasp_coffee.yaml}\n"
        "  b: {file: sideways_grasp_dining.yaml}\n"
        "skills:\n"
        "  grasp:\n"
        "    - {primitive: a, when: {surface: high}}\n"
        "    - {primitive: b}\n"
    )
    library = PrimitiveLibrary.load(tmp_path / "library.yaml")
    assert library.select("grasp", PrimitiveContext(surface="high")).name == "a"
    assert library.select("grasp", PrimitiveContext(surface="low")).name == "b"


def test_many_to_many(library: PrimitiveLibrary) -> None:
    assert set(library.skills_using("grasp_dining")) == {"grasp", "place"}
    high = PrimitiveContext(surface="high", surface_height_m=0.74)
    place = library.select("place", high)
    assert place.dmp is library.select("grasp", high).dmp
    assert len({r.primitive for r in library.rules("grasp")}) == 2


def test_the_server_gets_a_position_primitive(library: PrimitiveLibrary) -> None:
    dmp = library.select("grasp", PrimitiveContext(surface="low")).dmp
    stepper = DMPStepper(dmp.subset(("x", "y", "z")))
    stepper.begin(dmp.start[:3], dmp.goal[:3], dmp.duration_s)
    position, velocity = stepper.step(0.01)
    assert position.shape == velocity.shape == (3,)


def test_unknown_names_list_the_choices(library: PrimitiveLibrary) -> None:
    with pytest.raises(UnknownNameError) as info:
        library.select("pour")
    assert info.value.available == ("grasp", "place")
    assert isinstance(info.value, InputError)
    with pytest.raises(UnknownNameError) as info:
        library.primitive("grasp_kitchen")
    assert set(info.value.available) == {
        "grasp_dining",
        "grasp_coffee",
        "grasp_top_down",
    }


def _library(tmp_path: Path, text: str) -> Path:
    for name in ("grasp_dining.yaml", "grasp_coffee.yaml"):
        shutil.copy(SHIPPED / name, tmp_path / name)
    path = tmp_path / "library.yaml"
    path.write_text(text)
    return path


HEAD = """schema_version: 1
primitives:
  a: {file: grasp_dining.yaml}
  b: {file: grasp_coffee.yaml}
skills:
"""


@pytest.mark.parametrize(
    ("skills", "line", "words"),
    [
        ("  grasp:\n    - {primitive: c}\n", 7, "unknown primitive 'c'"),
        (
            "  grasp:\n    - {primitive: a}\n    - {primitive: b}\n",
            8,
            "never be chosen",
        ),
        ("  grasp: []\n", 6, "no rules"),
        (
            "  grasp:\n    - primitive: a\n"
            "      when: {surface_height_m: {min: 1, max: 0.5}}\n",
            8,
            "not below",
        ),
        (
            "  grasp:\n    - {primitive: a, when: {surface_height_m: {}}}\n",
            7,
            "neither",
        ),
        (
            "  grasp:\n    - {primitive: a, when: {colour: {max: 1}}}\n",
            7,
            "unknown key",
        ),
    ],
)
def test_bad_libraries_name_file_and_line(
    tmp_path: Path, skills: str, line: int, words: str
) -> None:
    path = _library(tmp_path, HEAD + skills)
    with pytest.raises(LibraryError) as info:
        PrimitiveLibrary.load(path)
    assert words in str(info.value)
    assert info.value.line == line
    assert info.value.source == str(path)


def test_unknown_primitive_lists_the_valid_ones(tmp_path: Path) -> None:
    path = _library(tmp_path, HEAD + "  grasp:\n    - {primitive: c}\n")
    with pytest.raises(LibraryError) as info:
        PrimitiveLibrary.load(path)
    assert info.value.choices == ("a", "b")


def test_missing_primitive_file(tmp_path: Path) -> None:
    path = _library(
        tmp_path, HEAD.replace("grasp_coffee", "nope") + "  g:\n    - {primitive: a}\n"
    )
    with pytest.raises(LibraryError) as info:
        PrimitiveLibrary.load(path)
    assert "nope.yaml" in str(info.value) and info.value.line == 4


def test_schema_version(tmp_path: Path) -> None:
    path = _library(
        tmp_path,
        HEAD.replace("schema_version: 1", "schema_version: 3")
        + "  g:\n    - {primitive: a}\n",
    )
    with pytest.raises(UnsupportedSchemaError):
        PrimitiveLibrary.load(path)


def test_no_matching_rule_lists_the_rules(tmp_path: Path) -> None:
    path = _library(
        tmp_path,
        HEAD + "  g:\n    - {primitive: a, when: {object_size_m: {min: 0.2}}}\n",
    )
    library = PrimitiveLibrary.load(path)
    with pytest.raises(NoMatchingPrimitiveError) as info:
        library.select("g", PrimitiveContext(object_size_m=0.05))
    assert info.value.rules == ("a if object_size_m >= 0.2",)
    assert "object_size_m=0.05" in str(info.value)
    assert library.select("g", PrimitiveContext(object_size_m=0.3)).name == "a"
