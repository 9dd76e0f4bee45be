"""Argument types of the ``lucy`` flags: numbers that are finite and in range.

argparse calls these on the text of a flag; a bad value raises
``argparse.ArgumentTypeError`` with the range in the message, which the parser
(:class:`executive.cli.LucyArgumentParser`) prints as one line with exit code 2,
before anything is loaded or built.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path

from common.limits import MAX_SEED

__all__ = (
    "MAX_SEED",
    "bounded_float",
    "bounded_int",
    "finite_triple",
    "input_file",
    "output_path",
    "png_path",
    "seed",
)


def _number(text: str, kind: type[int] | type[float]) -> int | float:
    try:
        value = kind(text)
    except ValueError:
        what = "a whole number" if kind is int else "a number"
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def bounded_float(
    low: float, high: float, *, low_open: bool = False
) -> Callable[[str], float]:
    """A flag type: a finite float in ``[low, high]`` (``(low, high]`` if open).

    Args:
        low: the smallest value.
        high: the largest value.
        low_open: exclude ``low`` itself (a duration must be > 0).
    """

    def parse(text: str) -> float:
        value = float(_number(text, float))
        if value < low or value > high or (low_open and value == low):
            bracket = "(" if low_open else "["
            raise argparse.ArgumentTypeError(
                f"{text!r} is outside {bracket}{low:g}, {high:g}]"
            )
        return value

    return parse


def bounded_int(low: int, high: int) -> Callable[[str], int]:
    """A flag type: a whole number in ``[low, high]``.

    Args:
        low: the smallest value.
        high: the largest value.
    """

    def parse(text: str) -> int:
        value = int(_number(text, int))
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{text!r} is outside [{low}, {high}]")
        return value

    return parse


#: A seed: a whole number in [0, MAX_SEED].
seed = bounded_int(0, MAX_SEED)


def finite_triple(text: str) -> tuple[float, float, float]:
    """A flag type: ``DX,DY,DZ``, three finite numbers within 10 (metres).

    Args:
        text: the flag's value.
    """
    parts = text.split(",")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected DX,DY,DZ in metres, got {text!r}")
    parse = bounded_float(-10.0, 10.0)
    x, y, z = (parse(p.strip()) for p in parts)
    return (x, y, z)


def output_path(text: str) -> Path:
    """A flag type: a file Lucy will write; its folder must exist and be writable.

    Checked when the flag is parsed, so a bad path fails before any work is done.

    Args:
        text: the flag's value.
    """
    import os

    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is a directory, not a file")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(
            f"the folder of {text!r} does not exist ({folder}); create it first"
        )
    if not os.access(folder, os.W_OK) or (
        path.exists() and not os.access(path, os.W_OK)
    ):
        raise argparse.ArgumentTypeError(f"{text!r} is not writable")
    return path


def png_path(text: str) -> Path:
    """A flag type: a PNG file Lucy will write (``.png``, folder writable).

    Args:
        text: the flag's value.
    """
    path = output_path(text)
    if path.suffix.lower() != ".png":
        raise argparse.ArgumentTypeError(f"{text!r} does not end in .png")
    return path


def input_file(text: str) -> Path:
    """A flag type: a file Lucy will read; it must exist.

    Args:
        text: the flag's value.
    """
    path = Path(text)
    if not path.is_file():
        what = "is a directory" if path.is_dir() else "does not exist"
        raise argparse.ArgumentTypeError(f"{text!r} {what}")
    return path
