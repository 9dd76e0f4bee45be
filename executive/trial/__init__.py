"""One trial: request, rig, the tick loop, the referee's judgement, the record.

``run`` (:func:`run_trial`), ``rig`` (the simulation with the robot, built once per
scene and object), ``judge`` (the referee's verdict after the tree). The tick loop
itself is :mod:`executive.runner`.
"""

from executive.trial.judge import (
    JudgeParams,
    RefereeReason,
    TrialJudge,
    Verdict,
    outcome_class,
)
from executive.trial.rig import (
    Rig,
    build_rig,
    cached_rig,
)
from executive.trial.run import (
    Faults,
    OffsetPerception,
    TrialRequest,
    run_trial,
)

__all__ = (
    "Faults",
    "JudgeParams",
    "OffsetPerception",
    "RefereeReason",
    "Rig",
    "TrialJudge",
    "TrialRequest",
    "Verdict",
    "build_rig",
    "cached_rig",
    "outcome_class",
    "run_trial",
)
