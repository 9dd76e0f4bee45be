"""Bad input of every kind: exit code 2, one line, the file and line, no traceback.

A table of malformed files and flags, run through the ``lucy`` command in this
process (``executive.cli.main``): each case writes its files into a fresh folder,
runs one command and checks the promise of the README. The message is one line on
stderr starting ``lucy``, it names the file (and the line, where the case says
which) and holds the case's words; nothing raises past ``main`` (an unexpected
exception fails the test with its traceback), and nothing takes more than a few
seconds (``pytest-timeout``). A few cases run the real console script in a process
of its own, to see the exit code and the stream a user sees.
"""

from __future__ import annotations

import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from common import REPO_ROOT
from executive.cli import main

CONFIGS = REPO_ROOT / "configs"
#: Every case must answer within this [s] (a hang or a runaway loop fails).
CASE_TIMEOUT_S = 20


def _text(rel: str) -> str:
    return (CONFIGS / rel).read_text(encoding="utf-8")


def _sub(rel: str, old: str, new: str) -> str:
    text = _text(rel)
    assert old in text, f"{old!r} not in {rel}"
    return text.replace(old, new, 1)


SCENE = "scenes/dining_table.yaml"
OBJECT = "objects/mug.yaml"
TASK = "tasks/grasp.yaml"
DEMO = "demos/grasp_dining.yaml"
PRIMITIVE = "primitives/sideways_grasp_dining.yaml"

#: A small campaign the cases change one thing of.
CAMPAIGN = """name: small
task: {task}
scenes: [dining_table, coffee_table]
objects: [mug, cup]
seeds: [1, 2]
max_sim_time_s: 60
reference:
  mug: {dining_table: 7, coffee_table: 10}
"""

TREE_MIN = """name: t
root:
  skill: detect
"""


def _campaign() -> str:
    return CAMPAIGN.replace("{task}", str(CONFIGS / TASK))


@dataclass(frozen=True)
class Case:
    """One bad input.

    Attributes:
        id: the test id.
        argv: the command line; ``{dir}`` is the case's folder.
        files: file name -> text (or bytes) written into the folder first.
        words: each must appear in the message.
        at: ``NAME:LINE`` (or ``NAME``) that must appear in the message: the file
            (a name from ``files``) and, where known, its line.
        subprocess: run the installed console script in its own process.
    """

    id: str
    argv: tuple[str, ...]
    files: dict[str, str | bytes] = field(default_factory=dict)
    words: tuple[str, ...] = ()
    at: str | None = None
    subprocess: bool = False


def tree_case(
    id: str, text: str | bytes, words: tuple[str, ...], line: int | None = None
) -> Case:
    at = "t.yaml" if line is None else f"t.yaml:{line}"
    return Case(id, ("tree", "{dir}/t.yaml"), {"t.yaml": text}, words, at)


def view_scene(
    id: str, text: str, words: tuple[str, ...], line: int | None = None
) -> Case:
    at = "s.yaml" if line is None else f"s.yaml:{line}"
    return Case(
        id,
        ("view", "--scene", "{dir}/s.yaml", "--object", "mug", "--out", "{dir}/v.png"),
        {"s.yaml": text},
        words,
        at,
    )


def view_object(
    id: str, text: str, words: tuple[str, ...], line: int | None = None
) -> Case:
    at = "o.yaml" if line is None else f"o.yaml:{line}"
    return Case(
        id,
        (
            "view",
            "--scene",
            "dining_table",
            "--object",
            "{dir}/o.yaml",
            "--out",
            "{dir}/v.png",
        ),
        {"o.yaml": text},
        words,
        at,
    )


def campaign_case(
    id: str,
    text: str,
    words: tuple[str, ...],
    at: str | None = "c.yaml",
    extra: tuple[str, ...] = (),
    files: dict[str, str | bytes] | None = None,
) -> Case:
    return Case(
        id,
        ("campaign", "{dir}/c.yaml", "--out", "{dir}/out", "--no-progress", *extra),
        {"c.yaml": text, **(files or {})},
        words,
        at,
    )


def run_case(
    id: str,
    flags: tuple[str, ...],
    words: tuple[str, ...],
    files: dict[str, str | bytes] | None = None,
    at: str | None = None,
    task: str | None = None,
) -> Case:
    return Case(
        id,
        (
            "run",
            task or str(CONFIGS / TASK),
            "--scene",
            "dining_table",
            "--object",
            "mug",
            *flags,
        ),
        files or {},
        words,
        at,
    )


def _nested_decorators(n: int) -> str:
    text, indent = "name: t\nroot:\n", "  "
    for _ in range(n):
        text += f"{indent}inverter:\n{indent}child:\n"
        indent += "  "
    return text + f"{indent}skill: detect\n"


BOMB = (
    "name: t\nroot:\n  skill: detect\n  params:\n"
    '    a: &a ["x","x","x","x","x","x","x","x","x"]\n'
    "    b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\n"
    "    c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
    "    d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]\n"
    "    e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d]\n"
    "    f: &f [*e,*e,*e,*e,*e,*e,*e,*e,*e]\n"
    "    g: &g [*f,*f,*f,*f,*f,*f,*f,*f,*f]\n"
)

DEMO_CSV = "t,x,y,z\n0.0,0.36,0.078,0.86\n0.1,0.37,0.078,0.86\n0.2,0.38,0.078,0.85\n0.3,0.39,0.078,0.84\n0.4,0.40,0.078,0.83\n0.5,0.41,0.078,0.82\n"


def _csv(line: int, new: str) -> str:
    rows = DEMO_CSV.splitlines()
    rows[line - 1] = new
    return "\n".join(rows) + "\n"


def learn(
    id: str,
    csv: str,
    words: tuple[str, ...],
    line: int | None = None,
    extra: tuple[str, ...] = (),
) -> Case:
    # A bad flag names the flag, not the file.
    at = None if extra else "d.csv" if line is None else f"d.csv:{line}"
    return Case(
        id,
        ("primitive", "learn", "{dir}/d.csv", "--out", "{dir}/p.yaml", *extra),
        {"d.csv": csv},
        words,
        at,
    )


def rollout(
    id: str,
    text: str | None,
    words: tuple[str, ...],
    line: int | None = None,
    extra: tuple[str, ...] = (),
) -> Case:
    files: dict[str, str | bytes] = {
        "p.yaml": text if text is not None else _text(PRIMITIVE)
    }
    at = None if text is None else ("p.yaml" if line is None else f"p.yaml:{line}")
    return Case(
        id,
        ("primitive", "rollout", "{dir}/p.yaml", "--out", "{dir}/r.csv", *extra),
        files,
        words,
        at,
    )


CASES: list[Case] = [
    # ---------------------------------------------------------- YAML itself
    tree_case(
        "yaml-nul", "name: t\nroot:\n  skill: de\x00tect\n", ("control character",), 3
    ),
    tree_case(
        "yaml-bell", "name: t\x07\nroot: {skill: detect}\n", ("control character",), 1
    ),
    tree_case("yaml-alias-bomb", BOMB, ("aliases",)),
    tree_case("yaml-400-decorators", _nested_decorators(400), ("nests",)),
    tree_case(
        "yaml-5000-brackets",
        "name: t\nroot: " + "[" * 5000 + "]" * 5000 + "\n",
        ("nests",),
        2,
    ),
    tree_case("yaml-latin1", b"name: t\nroot: {skill: d\xe9tect}\n", ("UTF-8",), 2),
    tree_case("yaml-empty", "", ("empty",)),
    tree_case("yaml-only-comments", "# nothing here\n", ("empty",)),
    tree_case(
        "yaml-duplicate-key",
        "name: t\nname: u\nroot: {skill: detect}\n",
        ("not valid YAML",),
        2,
    ),
    tree_case(
        "yaml-tab-indent", "name: t\nroot:\n\tskill: detect\n", ("not valid YAML",), 3
    ),
    tree_case(
        "yaml-unclosed-bracket", "name: t\nroot: {skill: detect\n", ("not valid YAML",)
    ),
    tree_case("yaml-top-level-list", "- name: t\n", ("mapping",)),
    tree_case("yaml-top-level-scalar", "just words\n", ("mapping",)),
    tree_case(
        "yaml-too-large",
        "name: t\nroot: {skill: detect}\n" + "# " + "x" * (4 * 1024 * 1024) + "\n",
        ("bytes",),
    ),
    Case(
        "yaml-missing-file",
        ("tree", "{dir}/none.yaml"),
        {},
        ("not found",),
        "none.yaml",
    ),
    Case("yaml-directory", ("tree", "{dir}"), {"x.yaml": "a: 1\n"}, ("not a file",)),
    # ------------------------------------------------------------ task trees
    tree_case(
        "tree-unknown-kind",
        "name: t\nroot:\n  sequnce: s\n  memory: true\n  children: [{skill: detect}]\n",
        ("unknown node kind", "sequence"),
        3,
    ),
    tree_case(
        "tree-unknown-node-key",
        "name: t\nroot:\n  skill: detect\n  parms: {}\n",
        ("unknown key 'parms'",),
        4,
    ),
    tree_case(
        "tree-missing-memory",
        "name: t\nroot:\n  sequence: s\n  children: [{skill: detect}]\n",
        ("memory",),
        3,
    ),
    tree_case(
        "tree-unknown-skill",
        "name: t\nroot:\n  skill: detecct\n",
        ("unknown skill", "detect"),
        3,
    ),
    tree_case(
        "tree-unknown-param",
        "name: t\nroot:\n  skill: align\n  params: {reach_hihg_m: 0.6}\n",
        ("reach_hihg_m", "reach_high_m"),
        4,
    ),
    tree_case(
        "tree-param-type",
        "name: t\nroot:\n  skill: align\n  params: {reach_high_m: far}\n",
        ("reach_high_m",),
        4,
    ),
    tree_case(
        "tree-param-nan",
        "name: t\nroot:\n  skill: align\n  params: {reach_high_m: .nan}\n",
        ("finite",),
        4,
    ),
    tree_case(
        "tree-param-inf",
        "name: t\nroot:\n  skill: align\n  params: {reach_high_m: .inf}\n",
        ("finite",),
        4,
    ),
    tree_case(
        "tree-unknown-success",
        "name: t\nsuccess: carried\nroot: {skill: detect}\n",
        ("success criterion", "held"),
        2,
    ),
    tree_case(
        "tree-include-missing",
        "name: t\nroot:\n  include: nowhere.yaml\n",
        ("nowhere.yaml",),
        3,
    ),
    Case(
        "tree-include-cycle",
        ("tree", "{dir}/t.yaml"),
        {
            "t.yaml": "name: t\nroot:\n  include: u.yaml\n",
            "u.yaml": "name: u\nroot:\n  include: t.yaml\n",
        },
        ("cycle",),
        "u.yaml:3",
    ),
    tree_case(
        "tree-arg-required",
        "name: t\nargs: {object: null}\nroot: {skill: detect, params: {object: '{object}'}}\n",
        ("needs argument 'object'",),
    ),
    Case(
        "tree-arg-unknown",
        ("tree", "{dir}/t.yaml", "--arg", "colour=red"),
        {"t.yaml": TREE_MIN},
        ("no argument 'colour'",),
        "t.yaml",
    ),
    Case(
        "tree-arg-format",
        ("tree", "{dir}/t.yaml", "--arg", "colour"),
        {"t.yaml": TREE_MIN},
        ("NAME=VALUE",),
    ),
    tree_case(
        "tree-bad-name",
        "name: t\nroot:\n  skill: detect\n  name: a/b\n",
        ("invalid node name",),
        4,
    ),
    tree_case(
        "tree-empty-children",
        "name: t\nroot:\n  sequence: s\n  memory: true\n  children: []\n",
        ("no children",),
        5,
    ),
    tree_case(
        "tree-decorator-without-child",
        "name: t\nroot:\n  retry: {attempts: 2}\n",
        ("needs a child",),
        3,
    ),
    tree_case(
        "tree-retry-zero",
        "name: t\nroot:\n  retry: {attempts: 0}\n  child: {skill: detect}\n",
        ("attempts",),
        3,
    ),
    tree_case(
        "tree-timeout-negative",
        "name: t\nroot:\n  timeout: {duration_s: -1}\n  child: {skill: detect}\n",
        ("duration_s",),
        3,
    ),
    tree_case(
        "tree-timeout-nan",
        "name: t\nroot:\n  timeout: {duration_s: .nan}\n  child: {skill: detect}\n",
        ("finite",),
        3,
    ),
    tree_case(
        "tree-parallel-policy",
        "name: t\nroot:\n  parallel: p\n  policy: sometimes\n  children: [{skill: detect}]\n",
        ("policy", "success_on_all"),
        4,
    ),
    tree_case(
        "tree-unknown-port",
        "name: t\nroot:\n  skill: detect\n  out: {where: target_pose}\n",
        ("port 'where'",),
        4,
    ),
    tree_case(
        "tree-bad-key",
        "name: t\nroot:\n  skill: detect\n  out: {target: Target-Pose}\n",
        ("blackboard key",),
        4,
    ),
    tree_case(
        "tree-unwritten-key",
        "name: t\nroot:\n  skill: align\n  in: {target: somewhere}\n",
        ("somewhere",),
        3,
    ),
    tree_case("tree-missing-root", "name: t\n", ("missing required key 'root'",)),
    tree_case(
        "tree-unknown-top-key",
        "name: t\nrot: {skill: detect}\nroot: {skill: detect}\n",
        ("unknown key 'rot'",),
        2,
    ),
    tree_case(
        "tree-params-not-mapping",
        "name: t\nroot:\n  skill: detect\n  params: [1, 2]\n",
        ("mapping",),
        4,
    ),
    # ---------------------------------------------------------------- scenes
    view_scene(
        "scene-typo-required-key",
        _sub(SCENE, "placement:", "placment:"),
        ("unknown key 'placment'", "placement"),
    ),
    view_scene(
        "scene-missing-key",
        _sub(SCENE, "pregrasp_configuration:", "# pregrasp_configuration:"),
        ("missing required key 'pregrasp_configuration'",),
    ),
    view_scene(
        "scene-height-nan",
        _sub(SCENE, "top_height_m: 0.74", "top_height_m: .nan"),
        ("top_height_m", "finite"),
    ),
    view_scene(
        "scene-height-negative",
        _sub(SCENE, "top_height_m: 0.74", "top_height_m: -0.74"),
        ("top_height_m",),
    ),
    view_scene(
        "scene-height-huge",
        _sub(SCENE, "top_height_m: 0.74", "top_height_m: 1e400"),
        ("top_height_m",),
    ),
    view_scene(
        "scene-top-size-three",
        _sub(SCENE, "top_size_m: [", "top_size_m: [0.5, "),
        ("top_size_m",),
    ),
    view_scene(
        "scene-rgba-three",
        _sub(SCENE, "rgba: [0.55, 0.36, 0.2, 1.0]", "rgba: [0.55, 0.36, 0.2]"),
        ("rgba", "4 values"),
    ),
    view_scene(
        "scene-rgba-range",
        _sub(SCENE, "rgba: [0.55, 0.36, 0.2, 1.0]", "rgba: [5.5, 0.36, 0.2, 1.0]"),
        ("rgba",),
    ),
    view_scene(
        "scene-iterations-huge",
        _text(SCENE) + "physics: {iterations: 99999999999}\n",
        ("iterations", "10000"),
    ),
    view_scene(
        "scene-timestep-zero",
        _text(SCENE) + "physics: {timestep_s: 0}\n",
        ("timestep_s",),
    ),
    view_scene(
        "scene-integrator",
        _text(SCENE) + "physics: {integrator: leapfrog}\n",
        ("integrator",),
    ),
    view_scene(
        "scene-unknown-configuration",
        _sub(SCENE, "pregrasp_configuration: ", "pregrasp_configuration: nowhere_"),
        ("configuration",),
    ),
    view_scene(
        "scene-unknown-key", _text(SCENE) + "carpet: red\n", ("unknown key 'carpet'",)
    ),
    view_scene(
        "scene-floor-huge", _text(SCENE) + "floor_size_m: [1e9, 4]\n", ("floor_size_m",)
    ),
    view_scene(
        "scene-msaa",
        _text(SCENE) + "rendering: {msaa_samples: 1000}\n",
        ("msaa_samples",),
    ),
    view_scene("scene-not-mapping", "- a\n- b\n", ("mapping",)),
    Case(
        "scene-unknown-name",
        ("view", "--scene", "attic", "--object", "mug", "--out", "{dir}/v.png"),
        {},
        ("unknown scene 'attic'", "dining_table"),
    ),
    # --------------------------------------------------------------- objects
    view_object(
        "object-mass-nan",
        _sub(OBJECT, "mass_kg:", "mass_kg: .nan #"),
        ("mass_kg", "finite"),
    ),
    view_object(
        "object-mass-1e400", _sub(OBJECT, "mass_kg:", "mass_kg: 1e400 #"), ("mass_kg",)
    ),
    view_object(
        "object-mass-negative", _sub(OBJECT, "mass_kg:", "mass_kg: -1 #"), ("mass_kg",)
    ),
    view_object(
        "object-mass-huge", _sub(OBJECT, "mass_kg:", "mass_kg: 5000 #"), ("mass_kg",)
    ),
    view_object(
        "object-rgba-three",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0]\nshape: {box: {size_m: [0.05, 0.05, 0.05]}}\n",
        ("rgba", "4 values"),
        3,
    ),
    view_object(
        "object-no-shape",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape: {}\n",
        ("shape",),
        4,
    ),
    view_object(
        "object-two-shapes",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape: {box: {size_m: [0.05, 0.05, 0.05]}, sphere: {diameter_m: 0.05}}\n",
        ("shape",),
        4,
    ),
    view_object(
        "object-tube-inside-out",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape:\n  tube:\n    outer_diameter_m: 0.05\n    inner_diameter_m: 0.08\n    height_m: 0.05\n",
        ("inner_diameter_m",),
        7,
    ),
    view_object(
        "object-segments-huge",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape:\n  tube:\n    outer_diameter_m: 0.08\n    inner_diameter_m: 0.05\n    height_m: 0.05\n    segments: 100000000\n",
        ("segments", "128"),
        9,
    ),
    view_object(
        "object-segments-few",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape:\n  tube:\n    outer_diameter_m: 0.08\n    inner_diameter_m: 0.05\n    height_m: 0.05\n    segments: 3\n",
        ("segments",),
        9,
    ),
    view_object(
        "object-size-negative",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape: {box: {size_m: [0.05, -0.05, 0.05]}}\n",
        ("size_m",),
        4,
    ),
    view_object(
        "object-size-huge",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape: {box: {size_m: [0.05, 50, 0.05]}}\n",
        ("size_m",),
        4,
    ),
    view_object(
        "object-condim",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\ncondim: 5\nshape: {box: {size_m: [0.05, 0.05, 0.05]}}\n",
        ("condim",),
        4,
    ),
    view_object(
        "object-friction",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nfriction: [-1, 0.01, 0.0001]\nshape: {box: {size_m: [0.05, 0.05, 0.05]}}\n",
        ("friction",),
        4,
    ),
    view_object(
        "object-unknown-key",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\ncolour: red\nshape: {box: {size_m: [0.05, 0.05, 0.05]}}\n",
        ("unknown key 'colour'",),
        4,
    ),
    view_object(
        "object-typo-key",
        "name: o\nmass_kgs: 0.1\nrgba: [1, 0, 0, 1]\nshape: {box: {size_m: [0.05, 0.05, 0.05]}}\n",
        ("unknown key 'mass_kgs'", "mass_kg"),
        2,
    ),
    view_object(
        "object-part-type",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape:\n  box: {size_m: [0.05, 0.05, 0.05]}\n  extra_parts: [{type: cone, size_m: [0.1], pos_m: [0, 0, 0]}]\n",
        ("type",),
        6,
    ),
    view_object(
        "object-part-sizes",
        "name: o\nmass_kg: 0.1\nrgba: [1, 0, 0, 1]\nshape:\n  box: {size_m: [0.05, 0.05, 0.05]}\n  extra_parts: [{type: box, size_m: [0.1], pos_m: [0, 0, 0]}]\n",
        ("size_m",),
    ),
    Case(
        "object-unknown-name",
        ("view", "--scene", "dining_table", "--object", "vase", "--out", "{dir}/v.png"),
        {},
        ("unknown object 'vase'", "mug"),
    ),
    # ------------------------------------------------------------- campaigns
    campaign_case(
        "campaign-unknown-object",
        _campaign().replace("[mug, cup]", "[mug, cupp]"),
        ("unknown object 'cupp'", "cup"),
        "c.yaml:4",
    ),
    campaign_case(
        "campaign-unknown-scene",
        _campaign().replace("[dining_table, coffee_table]", "[dining_table, attic]"),
        ("unknown scene 'attic'",),
        "c.yaml:3",
    ),
    campaign_case(
        "campaign-negative-seed",
        _campaign().replace("seeds: [1, 2]", "seeds: [1, -2]"),
        ("seeds",),
        "c.yaml:5",
    ),
    campaign_case(
        "campaign-duplicate-object",
        _campaign().replace("[mug, cup]", "[mug, mug]"),
        ("twice",),
        "c.yaml:4",
    ),
    campaign_case(
        "campaign-duplicate-seed",
        _campaign().replace("seeds: [1, 2]", "seeds: [1, 1]"),
        ("twice",),
        "c.yaml:5",
    ),
    campaign_case(
        "campaign-no-seeds",
        _campaign().replace("seeds: [1, 2]", "seeds: []"),
        ("seeds",),
        "c.yaml:5",
    ),
    campaign_case(
        "campaign-task-missing",
        _campaign().replace(str(CONFIGS / TASK), "tasks/nowhere.yaml"),
        ("nowhere.yaml",),
        "c.yaml",
    ),
    campaign_case(
        "campaign-budget-nan",
        _campaign().replace("max_sim_time_s: 60", "max_sim_time_s: .nan"),
        ("max_sim_time_s",),
        "c.yaml:6",
    ),
    campaign_case(
        "campaign-budget-negative",
        _campaign().replace("max_sim_time_s: 60", "max_sim_time_s: -1"),
        ("max_sim_time_s",),
        "c.yaml:6",
    ),
    campaign_case(
        "campaign-unknown-key",
        _campaign() + "workers: 3\n",
        ("unknown key 'workers'",),
        "c.yaml:9",
    ),
    campaign_case(
        "campaign-reference-object",
        _campaign().replace("  mug: {", "  vase: {"),
        ("vase",),
        "c.yaml:8",
    ),
    campaign_case(
        "campaign-reference-negative",
        _campaign().replace("dining_table: 7", "dining_table: -7"),
        ("reference",),
        "c.yaml:8",
    ),
    campaign_case(
        "campaign-bad-tree-arg",
        _campaign() + "args: {colour: red}\n",
        ("no argument 'colour'",),
        None,
    ),
    campaign_case(
        "campaign-tree-unknown-skill",
        _campaign().replace(str(CONFIGS / TASK), "t.yaml"),
        ("unknown skill",),
        "t.yaml:3",
        files={"t.yaml": "name: t\nroot:\n  skill: grab\n"},
    ),
    campaign_case(
        "campaign-out-is-a-file", _campaign(), ("is a file",), None, files={"out": "x"}
    ),
    campaign_case(
        "campaign-workers-zero",
        _campaign(),
        ("--workers",),
        None,
        extra=("--workers", "0"),
    ),
    campaign_case(
        "campaign-limit-zero", _campaign(), ("--limit",), None, extra=("--limit", "0")
    ),
    campaign_case(
        "campaign-backend",
        _campaign(),
        ("--backend",),
        None,
        extra=("--backend", "slurm"),
    ),
    campaign_case(
        "campaign-address-without-ray",
        _campaign(),
        ("--address",),
        None,
        extra=("--address", "auto"),
    ),
    campaign_case("campaign-empty", "", ("empty",), "c.yaml"),
    Case(
        "campaign-missing-file",
        ("campaign", "{dir}/none.yaml", "--out", "{dir}/out"),
        {},
        ("not found",),
        "none.yaml",
    ),
    # ------------------------------------------------------------- lucy run
    run_case("run-seed-negative", ("--seed", "-1"), ("--seed",)),
    run_case("run-seed-text", ("--seed", "abc"), ("--seed",)),
    run_case("run-seed-huge", ("--seed", str(2**80)), ("--seed",)),
    run_case("run-budget-nan", ("--budget", "nan"), ("--budget", "finite")),
    run_case("run-budget-zero", ("--budget", "0"), ("--budget",)),
    run_case("run-budget-negative", ("--budget", "-5"), ("--budget",)),
    run_case("run-budget-inf", ("--budget", "inf"), ("--budget",)),
    run_case("run-tick-rate-nan", ("--tick-rate", "nan"), ("--tick-rate",)),
    run_case("run-tick-rate-zero", ("--tick-rate", "0"), ("--tick-rate",)),
    run_case("run-pose-offset-nan", ("--pose-offset", "nan,0,0"), ("--pose-offset",)),
    run_case("run-pose-offset-two", ("--pose-offset", "1,2"), ("--pose-offset",)),
    run_case("run-pose-offset-far", ("--pose-offset", "100,0,0"), ("--pose-offset",)),
    run_case(
        "run-json-no-folder",
        ("--json", "{dir}/nowhere/r.json"),
        ("--json", "does not exist"),
    ),
    run_case("run-json-is-directory", ("--json", "{dir}"), ("--json", "directory")),
    run_case("run-rrd-no-folder", ("--rrd", "{dir}/nowhere/r.rrd"), ("--rrd",)),
    run_case("run-png-extension", ("--png", "{dir}/r.jpeg"), ("--png", ".png")),
    run_case("run-png-no-folder", ("--png", "{dir}/nowhere/r.png"), ("--png",)),
    Case(
        "run-unknown-scene",
        ("run", str(CONFIGS / TASK), "--scene", "attic", "--object", "mug"),
        {},
        ("unknown scene 'attic'",),
    ),
    Case(
        "run-unknown-object",
        ("run", str(CONFIGS / TASK), "--scene", "dining_table", "--object", "vase"),
        {},
        ("unknown object 'vase'",),
    ),
    Case(
        "run-task-missing",
        ("run", "{dir}/none.yaml", "--scene", "dining_table", "--object", "mug"),
        {},
        ("not found",),
        "none.yaml",
    ),
    run_case("run-arg-format", ("--arg", "x"), ("NAME=VALUE",)),
    run_case(
        "run-tree-bad",
        (),
        ("unknown skill",),
        files={"t.yaml": "name: t\nroot: {skill: grab}\n"},
        at="t.yaml:2",
        task="{dir}/t.yaml",
    ),
    run_case(
        "run-approach-unknown",
        (),
        ("unknown approach 'sidewayz'", "sideways_wall"),
        files={
            "t.yaml": "name: t\nroot:\n  sequence: s\n  memory: true\n  children:\n"
            "    - skill: detect\n    - skill: plan_grasp\n"
            "      params: {approaches: [sidewayz]}\n"
        },
        task="{dir}/t.yaml",
    ),
    run_case(
        "run-approach-file-bad",
        (),
        ("max_depth_m", "less than or equal to 0.2"),
        files={
            "t.yaml": "name: t\nroot:\n  sequence: s\n  memory: true\n  children:\n"
            "    - skill: detect\n    - skill: plan_grasp\n"
            "      params: {approaches: ['{dir}/deep.yaml']}\n",
            "deep.yaml": "name: deep\norientation: sideways\n"
            "primitives: {any: grasp_dining}\nmax_depth_m: 0.5\n",
        },
        at="deep.yaml:4",
        task="{dir}/t.yaml",
    ),
    Case(
        "run-missing-scene-flag",
        ("run", str(CONFIGS / TASK), "--object", "mug"),
        {},
        ("--scene",),
    ),
    run_case(
        "run-tick-rate-not-whole-steps",
        ("--tick-rate", "3"),
        ("--tick-rate", "whole number"),
    ),
    run_case("run-tick-rate-huge", ("--tick-rate", "1e9"), ("--tick-rate",)),
    # ------------------------------------------------------------ more files
    tree_case(
        "yaml-python-tag",
        "name: !!python/object:os.system t\nroot: {skill: detect}\n",
        ("tag",),
        1,
    ),
    tree_case(
        "yaml-custom-tag",
        "name: t\nroot: {skill: detect, params: {object: !thing x}}\n",
        ("tag",),
        2,
    ),
    tree_case(
        "yaml-two-documents",
        "name: t\nroot: {skill: detect}\n---\nname: u\n",
        ("not valid YAML",),
        3,
    ),
    tree_case("tree-name-list", "name: [t]\nroot: {skill: detect}\n", ("name",), 1),
    tree_case(
        "tree-param-wrong-type",
        "name: t\nroot: {skill: detect, params: {object: 5}}\n",
        ("object",),
        2,
    ),
    view_scene(
        "scene-region-off-table",
        _sub(SCENE, "x_from_near_edge_m: [", "x_from_near_edge_m: [5.0, 6.0] # ["),
        ("placement.x_from_near_edge_m", "table top"),
    ),
    view_scene(
        "scene-region-reversed",
        _sub(SCENE, "\n  y_m: [", "\n  y_m: [0.2, -0.2] # ["),
        ("placement.y_m",),
    ),
    view_scene("scene-extends-unknown", "extends: nowhere\n", ("extends", "nowhere")),
    campaign_case(
        "campaign-scenes-string",
        _campaign().replace(
            "scenes: [dining_table, coffee_table]", "scenes: dining_table"
        ),
        ("scenes",),
        "c.yaml:3",
    ),
    campaign_case(
        "campaign-reference-scene",
        _campaign().replace("coffee_table: 10}", "attic: 10}"),
        ("attic",),
        "c.yaml:8",
    ),
    campaign_case(
        "campaign-object-path-bad",
        _campaign().replace("[mug, cup]", "[mug, {dir}/o.yaml]"),
        ("o.yaml",),
        "o.yaml:2",
        files={
            "o.yaml": "name: o\nmass_kg: .nan\nrgba: [1, 0, 0, 1]\nshape: {box: {size_m: [0.05, 0.05, 0.05]}}\n"
        },
    ),
    Case(
        "demo-spec-unknown-scene",
        ("demo", "record", "{dir}/d.yaml", "--out", "{dir}/d.csv"),
        {"d.yaml": _sub(DEMO, "scene: dining_table", "scene: attic")},
        ("unknown scene 'attic'",),
        "d.yaml",
    ),
    Case(
        "demo-spec-unknown-object",
        ("demo", "record", "{dir}/d.yaml", "--out", "{dir}/d.csv"),
        {"d.yaml": _sub(DEMO, "object: noodle_box", "object: noodles")},
        ("unknown object 'noodles'",),
        "d.yaml",
    ),
    # ------------------------------------------------------------- lucy view
    Case(
        "view-width-zero",
        ("view", "--width", "0", "--out", "{dir}/v.png"),
        {},
        ("--width",),
    ),
    Case(
        "view-height-huge",
        ("view", "--height", "10000", "--out", "{dir}/v.png"),
        {},
        ("--height",),
    ),
    Case(
        "view-seed-negative",
        ("view", "--seed", "-3", "--out", "{dir}/v.png"),
        {},
        ("--seed",),
    ),
    Case("view-out-extension", ("view", "--out", "{dir}/v.bmp"), {}, ("--out", ".png")),
    # ----------------------------------------------------- demonstrations (CSV)
    learn("demo-time-nan", _csv(3, "nan,0.37,0.078,0.86"), ("not finite",), 3),
    learn("demo-value-nan", _csv(4, "0.2,nan,0.078,0.85"), ("not finite",), 4),
    learn("demo-position-1e300", _csv(4, "0.2,1e300,0.078,0.85"), ("beyond",), 4),
    learn("demo-time-backwards", _csv(4, "0.05,0.38,0.078,0.85"), ("time",)),
    learn("demo-text-value", _csv(5, "0.3,far,0.078,0.84"), ("not a number",), 5),
    learn("demo-missing-value", _csv(5, "0.3,0.39,0.078"), ("field",), 5),
    learn("demo-no-time-column", DEMO_CSV.replace("t,x,y,z", "time,x,y,z"), ("t",), 1),
    learn("demo-empty", "", ("empty",)),
    learn("demo-basis-one", DEMO_CSV, ("--basis",), None, ("--basis", "1")),
    learn("demo-basis-huge", DEMO_CSV, ("--basis",), None, ("--basis", "100000")),
    Case(
        "demo-learn-missing-file",
        ("primitive", "learn", "{dir}/none.csv", "--out", "{dir}/p.yaml"),
        {},
        ("not found",),
        "none.csv",
    ),
    # -------------------------------------------------------- primitive files
    rollout(
        "primitive-weights-1e308",
        _sub(PRIMITIVE, "  x: [0.013086945665402817,", "  x: [1e308,"),
        ("weights",),
        39,
    ),
    rollout(
        "primitive-unknown-key",
        _text(PRIMITIVE) + "colour: red\n",
        ("unknown key 'colour'",),
    ),
    rollout(
        "primitive-schema",
        _sub(PRIMITIVE, "schema_version: 1", "schema_version: 2"),
        ("schema",),
        3,
    ),
    rollout(
        "primitive-duration-nan",
        _sub(PRIMITIVE, "duration_s:", "duration_s: .nan #"),
        ("duration_s",),
        7,
    ),
    rollout("rollout-duration-nan", None, ("--duration",), None, ("--duration", "nan")),
    rollout("rollout-dt-zero", None, ("--dt",), None, ("--dt", "0")),
    rollout("rollout-start-count", None, ("--start",), None, ("--start", "1,2")),
    rollout("rollout-goal-nan", None, ("--goal",), None, ("--goal", "nan,0,0,0,0,0")),
    Case(
        "primitive-plot-missing",
        ("primitive", "plot", "{dir}/none.yaml", "--out", "{dir}/f.png"),
        {},
        ("not found",),
        "none.yaml",
    ),
    # --------------------------------------------------- demonstration files
    Case(
        "demo-spec-unknown-key",
        ("demo", "record", "{dir}/d.yaml", "--out", "{dir}/d.csv"),
        {"d.yaml": _text(DEMO) + "colour: red\n"},
        ("unknown key 'colour'",),
        "d.yaml",
    ),
    Case(
        "demo-spec-rate-zero",
        ("demo", "record", "{dir}/d.yaml", "--out", "{dir}/d.csv"),
        {"d.yaml": _sub(DEMO, "rate_hz: 30.0", "rate_hz: 0")},
        ("rate_hz",),
        "d.yaml",
    ),
    Case(
        "demo-spec-nan",
        ("demo", "record", "{dir}/d.yaml", "--out", "{dir}/d.csv"),
        {"d.yaml": _sub(DEMO, "rate_hz: 30.0", "rate_hz: .nan")},
        ("rate_hz",),
        "d.yaml",
    ),
    Case(
        "demo-spec-missing",
        ("demo", "record", "{dir}/none.yaml", "--out", "{dir}/d.csv"),
        {},
        ("not found",),
        "none.yaml",
    ),
    Case(
        "demo-out-no-folder",
        ("demo", "record", str(CONFIGS / DEMO), "--out", "{dir}/nowhere/d.csv"),
        {},
        ("--out",),
    ),
    # --------------------------------------------------------------- reports
    Case("report-no-results", ("report", "{dir}"), {}, ("trials.jsonl",)),
    Case(
        "report-against-missing",
        ("report", "{dir}", "--against", "{dir}/other"),
        {"trials.jsonl": ""},
        ("--against",),
    ),
    # ------------------------------------------------- the real console script
    Case(
        "console-seed-negative",
        (
            "run",
            str(CONFIGS / TASK),
            "--scene",
            "dining_table",
            "--object",
            "mug",
            "--seed",
            "-1",
        ),
        {},
        ("--seed",),
        None,
        True,
    ),
    Case(
        "console-scene-nan",
        ("view", "--scene", "{dir}/s.yaml", "--out", "{dir}/v.png"),
        {"s.yaml": _sub(SCENE, "top_height_m: 0.74", "top_height_m: .nan")},
        ("top_height_m",),
        "s.yaml",
        True,
    ),
    Case(
        "console-alias-bomb",
        ("tree", "{dir}/t.yaml"),
        {"t.yaml": BOMB},
        ("aliases",),
        "t.yaml",
        True,
    ),
]


def _write(folder: Path, files: dict[str, str | bytes]) -> None:
    for name, content in files.items():
        path = folder / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content.replace("{dir}", str(folder)), encoding="utf-8")


def _argv(case: Case, folder: Path) -> list[str]:
    return [a.replace("{dir}", str(folder)) for a in case.argv]


def test_the_table_is_large_and_ids_are_unique() -> None:
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids)
    assert len(CASES) >= 100


@pytest.mark.timeout(CASE_TIMEOUT_S)
@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_exits_2_with_one_line(
    case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _write(tmp_path, case.files)
    argv = _argv(case, tmp_path)
    if case.subprocess:
        result = subprocess.run(
            [sys.executable, "-m", "executive.cli", *argv],
            capture_output=True,
            text=True,
            check=False,
            cwd=REPO_ROOT,
            timeout=CASE_TIMEOUT_S,
        )
        code, err = result.returncode, result.stderr
    else:
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse: usage errors
            code = int(exc.code or 0)
        err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("lucy"), err
    for word in case.words:
        assert word in err, f"{word!r} not in {err!r}"
    if case.at is not None:
        name, _, line = case.at.partition(":")
        assert name in err, f"{name!r} not in {err!r}"
        if line:
            assert re.search(rf"{re.escape(name)}:{line}\b", err), (
                f"{case.at} not in {err!r}"
            )
