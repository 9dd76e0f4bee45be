# The paper's primitive library (Mitrevski et al.; ../shared/METHOD.md sections 2
# and 4), for configs/campaigns/table1_paper.yaml: ONE grasp primitive, recorded at
# the dining table, used on every surface. It is learned as the paper's code did:
# eq. 6 (`ijspeert`, the forcing term scaled by g - y0), alpha_x = 1, 150 basis
# functions with the authors' widths N^1.5 / (c_i alpha_x), per-basis locally
# weighted regression, the demonstration resampled to 100 points:
#
#   lucy primitive learn configs/demos/grasp_dining.csv \
#     --out configs/primitives/paper_grasp_dining.yaml --formulation ijspeert \
#     --alpha-x 1 --basis 150 --regression lwr --widths paper --samples 100
#
# The coffee table gets its own hand-set pregrasp configuration (the scene's
# `pregrasp_configuration`), as in the paper; the primitive is the same.
schema_version: 1

primitives:
  paper_grasp_dining:
    file: paper_grasp_dining.yaml
    description: >-
      The paper's grasp primitive: the dining-table demonstration learned with
      eq. 6, alpha_x = 1, 150 basis functions and LWR; used on both surfaces.

skills:
  grasp:
    - primitive: paper_grasp_dining
  place:
    - primitive: paper_grasp_dining
