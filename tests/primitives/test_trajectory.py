"""Trajectory: a frozen value with read-only, validated arrays."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from primitives import InvalidArgumentError, Trajectory


def _trajectory(**changes: object) -> Trajectory:
    t = np.linspace(0.0, 1.0, 5)
    y = np.column_stack([t, 2 * t])
    values: dict[str, object] = {"t": t, "y": y, "yd": y, "ydd": y, "dims": ("x", "z")}
    values.update(changes)
    return Trajectory(**values)  # type: ignore[arg-type]


def test_is_frozen_and_read_only() -> None:
    source = np.linspace(0.0, 1.0, 5)
    trajectory = _trajectory(t=source)
    source[0] = 9.0  # the trajectory holds a copy
    assert trajectory.t[0] == 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        trajectory.t = source  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        trajectory.y[0, 0] = 1.0
    assert (trajectory.n_steps, trajectory.n_dims, trajectory.duration_s) == (5, 2, 1.0)
    assert np.array_equal(trajectory.column("z"), 2 * trajectory.t)


@pytest.mark.parametrize(
    "changes",
    [
        {"t": np.array([0.0, 0.5, 0.4, 0.8, 1.0])},
        {"y": np.zeros((4, 2))},
        {"yd": np.zeros((5, 3))},
        {"ydd": np.full((5, 2), np.nan)},
        {"dims": ("x",)},
        {"dims": ("x", "x")},
        {"t": np.zeros((5, 1))},
    ],
)
def test_rejects_inconsistent_values(changes: dict[str, object]) -> None:
    with pytest.raises(InvalidArgumentError):
        _trajectory(**changes)
