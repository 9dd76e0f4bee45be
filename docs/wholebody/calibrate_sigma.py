"""Calibrate sigma_l and sigma_h of eq. (3) on our HSR model.

Sweeps the grasp point straight ahead of the base, at the grasp heights of the two
tables, holding the sideways grasp orientation (palm forward), and prints the
smallest singular value of the arm's position Jacobian at each reach, as found by
the whole-body server's own reach check (arm only). Run:

    .venv/bin/python docs/wholebody/calibrate_sigma.py
"""

from __future__ import annotations

import numpy as np

from world import HSR, Sim
from world.robot.kinematics import HSRKinematics
from world.robot.names import ARM_JOINTS, GRASP_SITE
from world.wholebody.reach import ReachCheck

#: Grasp heights: 3.5 cm above each table top (the centroid of a 7 cm box).
HEIGHTS_M = {"dining_table": 0.775, "coffee_table": 0.455}
#: Start of the search per table: elbow up at the dining table, elbow down (arm
#: tipped past horizontal) at the coffee table, as the pregrasp configurations.
SEEDS = {
    "dining_table": {"arm_flex_joint": -0.3, "wrist_flex_joint": -1.27},
    "coffee_table": {
        "arm_flex_joint": -2.2,
        "wrist_flex_joint": 0.63,
        "arm_lift_joint": 0.4,
    },
}


def main() -> None:
    """Print sigma_min against reach for both tables."""
    kin = HSRKinematics()
    sim = Sim.load("dining_table", "noodle_box")
    hsr = HSR(sim)
    limits = {j: hsr.joint_limits(j) for j in ARM_JOINTS}
    check = ReachCheck(kin, limits, iterations=400)
    neutral = dict(hsr.configuration("neutral"))
    R_palm_forward = kin.frame_pose(GRASP_SITE, kin.configuration(neutral))[:3, :3]
    for table, z in HEIGHTS_M.items():
        print(f"\n{table}: grasp point at z = {z} m, palm forward")
        print(f"{'ahead [m]':>10} {'reachable':>10} {'sigma_min':>10}")
        seed = {**neutral, **SEEDS[table]}
        for ahead in np.arange(0.40, 0.76, 0.01):
            result = check.check(
                seed,
                np.array([ahead, 0.078, z]),
                orientation_world=R_palm_forward,
                use_base=False,
                tolerance_m=0.002,
            )
            if not result.reachable:
                continue
            q = kin.configuration({**seed, **result.positions})
            jac = kin.frame_jacobian(GRASP_SITE, q, ARM_JOINTS)
            sigma = np.linalg.svd(jac[:3], compute_uv=False)[-1]
            print(f"{ahead:>10.2f} {'yes':>10} {sigma:>10.3f}")
            seed = {**seed, **result.positions}
    sim.close()


if __name__ == "__main__":
    main()
