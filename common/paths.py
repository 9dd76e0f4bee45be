"""Where the shipped data lives."""

from __future__ import annotations

from pathlib import Path

__all__ = ("REPO_ROOT", "configs_dir")

#: The checkout this package was installed from (``pip install -e``).
REPO_ROOT: Path = Path(__file__).resolve().parents[1]


def configs_dir() -> Path:
    """Return the ``configs/`` directory of the checkout.

    Returns:
        Absolute path of ``configs/`` (robots, scenes, objects, tasks, ...).
    """
    return REPO_ROOT / "configs"
