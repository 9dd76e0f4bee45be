"""One trial: the request, the rig, the referee's judgement, the typed record.

``request`` (:class:`TrialRequest`, :class:`Faults`: what defines a trial),
``run`` (:func:`run_trial`), ``rig`` (the simulation with the robot, built once per
scene and object), ``faults`` (where injected faults enter), ``judge`` (the
referee's verdict after the tree), ``record`` (:class:`TrialRecord`, its JSON
form), ``seeds`` (one seed, independent streams per consumer). The tick loop
itself is :mod:`executive.runner`.
"""

from executive.trial.faults import faulty_placement, faulty_robot
from executive.trial.judge import JudgeParams, TrialJudge, outcome_class
from executive.trial.record import (
    DetectionCheck,
    PlacementRecord,
    TrialError,
    TrialRecord,
    Verdict,
    failure_from_json,
    record_from_json,
)
from executive.trial.request import Faults, TrialRequest
from executive.trial.rig import Rig, build_rig, cached_rig
from executive.trial.run import load_trial_tree, run_trial
from executive.trial.seeds import TrialStreams

__all__ = (
    "DetectionCheck",
    "Faults",
    "JudgeParams",
    "PlacementRecord",
    "Rig",
    "TrialError",
    "TrialJudge",
    "TrialRecord",
    "TrialRequest",
    "TrialStreams",
    "Verdict",
    "build_rig",
    "cached_rig",
    "failure_from_json",
    "faulty_placement",
    "faulty_robot",
    "load_trial_tree",
    "outcome_class",
    "record_from_json",
    "run_trial",
)
