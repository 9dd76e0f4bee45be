"""Learn the appearance model the robot identifies objects by (``detect``'s ``object``).

Renders head-camera views of each object of configs/objects standing alone on the
single-table scenes (dining and coffee table), segments them and averages each
object's colour histogram and box extents (world/perception/appearance.py), then
writes configs/perception/appearance.yaml, which every rig's perception loads
(executive/trial/rig.py). The placements are drawn from ``--seed``, apart from the
campaigns' trial seeds' streams (executive/trial/seeds.py): the robot learns its
objects before it is asked for them, as a real robot would.

    .venv/bin/python tools/learn_appearance.py [--views 4] [--seed 20261221] [--out F]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from common import REPO_ROOT
from world.perception import (
    Perception,
    PerceptionParams,
    learn_appearance_from_views,
    render_training_views,
)
from world.scene import available_objects

OUT = REPO_ROOT / "configs" / "perception" / "appearance.yaml"
SCENES = ("dining_table", "coffee_table")


def main() -> None:
    """Learn the model from rendered views and write it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--views", type=int, default=4, help="views per object and table"
    )
    parser.add_argument(
        "--seed", type=int, default=20261221, help="seeds the placements"
    )
    parser.add_argument("--out", type=Path, default=OUT, help="the model file to write")
    args = parser.parse_args()
    objects = available_objects()
    views = render_training_views(
        SCENES, objects, views_per_object=args.views, seed=args.seed
    )
    model = learn_appearance_from_views(
        Perception(PerceptionParams(correction="extent")),
        views,
        np.random.default_rng(args.seed),
        note=(
            f"tools/learn_appearance.py --views {args.views} --seed {args.seed}: "
            f"{', '.join(SCENES)}"
        ),
    )
    path = model.save(args.out)
    print(f"wrote {path}: {len(model.objects)} objects")


if __name__ == "__main__":
    main()
