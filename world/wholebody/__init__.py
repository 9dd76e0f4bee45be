"""The whole-body action server: the paper's arm-first, base-near-singularity motion.

``server`` (:class:`WholeBodyServer`: the goal lifecycle), ``goals`` (goals,
feedback, results), ``params`` (its settings in the robot file), ``motion`` (the
stepping protocol a followed motion satisfies), ``linear_motion`` (a minimum-jerk
line), ``ik`` (WDLS and the m_cap split, eqs. 2-5), ``reach`` (the offline reach
check before a goal starts).
"""

from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePoseGoal,
    FollowMotionGoal,
    Goal,
    GoalState,
    MotionFeedback,
    MotionOutcome,
    MotionResult,
)
from world.wholebody.ik import (
    DampingParams,
    WDLSSolution,
    WDLSSolver,
    capability,
    limit_joint_velocities,
    split_velocity,
    wdls,
)
from world.wholebody.linear_motion import (
    LinearMotion,
    min_jerk,
    min_jerk_rate,
)
from world.wholebody.motion import (
    MotionSource,
)
from world.wholebody.params import (
    WholeBodyParams,
)
from world.wholebody.reach import (
    ReachCheck,
    ReachResult,
)
from world.wholebody.server import (
    WholeBodyServer,
)

__all__ = (
    "ArmConfigurationGoal",
    "BasePoseGoal",
    "DampingParams",
    "FollowMotionGoal",
    "Goal",
    "GoalState",
    "LinearMotion",
    "MotionFeedback",
    "MotionOutcome",
    "MotionResult",
    "MotionSource",
    "ReachCheck",
    "ReachResult",
    "WDLSSolution",
    "WDLSSolver",
    "WholeBodyParams",
    "WholeBodyServer",
    "capability",
    "limit_joint_velocities",
    "min_jerk",
    "min_jerk_rate",
    "split_velocity",
    "wdls",
)
