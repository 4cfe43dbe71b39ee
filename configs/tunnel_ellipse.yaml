# Paper, section III, third simulation: an ellipse region passes a tunnel by rotating.
# Values not in the paper are marked (chosen).
name: tunnel_ellipse
kind: paper                      # one of the paper's four simulations
description: ellipse (1 × 2.25 m) turns by π/2 to pass a tunnel at x1 = 5.5..6 m
duration: 12.0
snapshots: [0.0, 3.0, 4.0, 8.0, 9.0, 12.0]
region:
  shape: ellipse
  a: 1.0                         # semi-axis along y1, m
  b: 2.25                        # semi-axis along y2, m
motion:
  theta:                         # 0 on [0,2], 0→π/2 on [2,4], π/2 on [4,8], π/2→0 on [8,10], 0 on [10,12]
    knots: [[2.0, 0.0], [4.0, 1.5707963267948966], [8.0, 1.5707963267948966], [10.0, 0.0]]
  s1: {knots: [[0.0, 1.0]]}      # no scaling
  s2: {knots: [[0.0, 1.0]]}
obstacle:
  kind: tunnel
  x_min: 5.5                     # wall slab x1 ∈ [5.5, 6.0], m
  x_max: 6.0
  opening: 1.5                   # (chosen) gap |x2| < 1.5 m
