"""``lucy view`` writes the overview and head camera side by side."""

from __future__ import annotations

from pathlib import Path

import cv2
import pytest

from executive.cli import main


def test_view_writes_a_side_by_side_png(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "scene.png"
    assert (
        main(
            [
                "view",
                "--scene",
                "dining_table",
                "--object",
                "mug",
                "--seed",
                "3",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    image = cv2.imread(str(out))
    assert image.shape == (480, 1280, 3)
    assert image[:, :640].std() > 10 and image[:, 640:].std() > 10  # two real pictures
    assert "mug on dining_table, seed 3" in capsys.readouterr().out


def test_unknown_object_exits_2_listing_the_objects(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["view", "--object", "teapot", "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "unknown object 'teapot'" in err and "pringles_can" in err
    assert "Traceback" not in err
