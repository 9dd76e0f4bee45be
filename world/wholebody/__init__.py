"""The whole-body action server: the paper's arm-first, base-near-singularity motion.

``server`` (:class:`WholeBodyServer`: the goal lifecycle, and the executor of each
goal type), ``executor`` (:class:`GoalExecutor`: the contract of one goal kind, and
its :class:`Finish`), one executor per goal kind: ``follow`` (a motion of the grasp
point), ``configuration`` (arm joints on one minimum-jerk profile), ``base_pose``
(the base to a pose), ``base_path`` (the base along a path of waypoints, pure
pursuit); ``context`` (:class:`ExecutorContext`: the handles executors get),
``stall`` (:class:`StallDetector`: progress over a window), ``goals`` (goals,
feedback, results), ``params`` (its settings in the robot file), ``motion`` (the
stepping protocol a followed motion satisfies), ``linear_motion`` (a minimum-jerk
line), ``ik`` (WDLS and the m_cap split, eqs. 2-5), ``reach`` (the offline reach
check before a goal starts).

Notation: ``T_wg`` is the grasp point's pose in the world (odometry) frame (4, 4),
``T_world_frame`` the base frame frozen at a follow goal's start; positions in [m],
angles in [rad], times in sim seconds [s]; joint arrays are ordered as
``ARM_JOINTS``.
"""

from world.wholebody.base_path import (
    BasePathExecutor,
)
from world.wholebody.base_pose import (
    BasePoseExecutor,
)
from world.wholebody.configuration import (
    ArmConfigurationExecutor,
)
from world.wholebody.context import (
    ExecutorContext,
)
from world.wholebody.executor import (
    Finish,
    GoalExecutor,
)
from world.wholebody.follow import (
    FollowMotionExecutor,
)
from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePathGoal,
    BasePoseGoal,
    FeedbackLog,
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
    EXECUTORS,
    ExecutorFactory,
    WholeBodyServer,
)
from world.wholebody.stall import (
    StallDetector,
)

__all__ = (
    "EXECUTORS",
    "ArmConfigurationExecutor",
    "ArmConfigurationGoal",
    "BasePathExecutor",
    "BasePathGoal",
    "BasePoseExecutor",
    "BasePoseGoal",
    "DampingParams",
    "ExecutorContext",
    "ExecutorFactory",
    "FeedbackLog",
    "Finish",
    "FollowMotionExecutor",
    "FollowMotionGoal",
    "Goal",
    "GoalExecutor",
    "GoalState",
    "LinearMotion",
    "MotionFeedback",
    "MotionOutcome",
    "MotionResult",
    "MotionSource",
    "ReachCheck",
    "ReachResult",
    "StallDetector",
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
