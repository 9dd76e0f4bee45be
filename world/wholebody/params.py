"""Parameters of the whole-body server (``wholebody:`` in configs/robots/hsrb.yaml)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Annotated

from pydantic import Field

from common import SPEC_CONFIG
from world.wholebody.safety import SafetyParams

__all__ = ("WholeBodyParams",)

PositiveFloat = Annotated[float, Field(gt=0.0)]


def _default_joint_weights() -> dict[str, float]:
    # The lift is slow (0.15 m/s) and moves the torso and head with it; weigh it a
    # little so the flex joints do the fine work. Wrist roll barely moves the grasp
    # point; the others are even.
    return {
        "arm_lift_joint": 2.0,
        "arm_flex_joint": 1.0,
        "arm_roll_joint": 1.0,
        "wrist_flex_joint": 1.0,
        "wrist_roll_joint": 1.0,
    }


@dataclass(frozen=True, slots=True, kw_only=True)
class WholeBodyParams:
    r"""How the whole-body server controls the arm and the base.

    Attributes:
        control_rate_hz: control loop rate [Hz]; its period must be a whole number
            of physics steps.
        sigma_low: :math:`\sigma_l` of eq. (3): below it the arm stops and the base
            does the horizontal motion.
        sigma_high: :math:`\sigma_h`: above it the base stays still.
        position_gain: feedback gain on the planned-minus-executed position [1/s]
            (feed-forward plus feedback, as the original).
        orientation_gain: feedback gain on the orientation error [1/s].
        task_weights: WDLS task weights (x, y, z, rx, ry, rz). The original used
            ``diag(1, 1, 1, 0.4, 0.4, 0.4)``; on our model 0.4 leaves the grasp point
            about 2 cm short of lateral goals (the 5-joint arm cannot hold the
            orientation there), 0.1 reaches them (docs/wholebody.md).
        joint_weights: WDLS joint weights by arm joint (larger moves less).
        damping_lambda_max: largest WDLS damping, at a singular Jacobian.
        damping_epsilon: singular value where damping starts.
        max_hand_speed_mps: cap on the commanded grasp-point speed [m/s].
        max_rotation_speed_radps: cap on the commanded hand rotation speed [rad/s].
        safety: the safety stop from the robot's own sensing (wrist force,
            joint efforts, bumper) and the easing off after it
            (:mod:`world.wholebody.safety`).
        settle_time_s: time allowed after a motion's nominal end to converge [s].
        stall_window_s: progress is judged over this window after the motion's end.
        stall_progress_m: less progress than this over the window is a stall.
        base_position_gain: base pose goals: proportional gain [1/s].
        base_yaw_gain: base pose goals: heading gain [1/s].
        base_settle_speed_mps: a base goal succeeds once slower than this [m/s].
        joint_limit_margin: distance kept from joint limits [m or rad].
    """

    __pydantic_config__ = SPEC_CONFIG

    control_rate_hz: PositiveFloat = 100.0
    sigma_low: PositiveFloat = 0.06
    sigma_high: PositiveFloat = 0.12
    position_gain: PositiveFloat = 5.0
    orientation_gain: PositiveFloat = 2.0
    task_weights: tuple[float, float, float, float, float, float] = (
        1.0,
        1.0,
        1.0,
        0.1,
        0.1,
        0.1,
    )
    joint_weights: dict[str, float] = field(default_factory=_default_joint_weights)
    damping_lambda_max: Annotated[float, Field(ge=0.0)] = 0.04
    damping_epsilon: PositiveFloat = 0.04
    max_hand_speed_mps: PositiveFloat = 0.15
    max_rotation_speed_radps: PositiveFloat = 0.8
    safety: SafetyParams = field(default_factory=SafetyParams)
    settle_time_s: PositiveFloat = 3.0
    stall_window_s: PositiveFloat = 1.0
    stall_progress_m: PositiveFloat = 0.002
    base_position_gain: PositiveFloat = 1.0
    base_yaw_gain: PositiveFloat = 1.5
    base_settle_speed_mps: PositiveFloat = 0.01
    joint_limit_margin: Annotated[float, Field(ge=0.0)] = 0.005

    def __post_init__(self) -> None:
        """Check the thresholds are ordered.

        Raises:
            ValueError: ``sigma_high <= sigma_low``.
        """
        if self.sigma_high <= self.sigma_low:
            raise ValueError(
                f"sigma_high ({self.sigma_high}) must exceed sigma_low "
                f"({self.sigma_low})"
            )

    @property
    def period_s(self) -> float:
        """Control period [s]."""
        return 1.0 / self.control_rate_hz
