# Paper, section III, fourth simulation: a ring region passes a tunnel by rotating.
# Values not in the paper are marked (chosen); see ../shared/paper/RECONSTRUCTION.md.
name: tunnel_ring
description: ring (outer 1.2 × 2.7 m, hole 0.5 × 2.0 m) turns by π/2 to pass a tunnel at x1 = 5.5..6 m
num_robots: 100
duration: 12.0
snapshots: [0.0, 3.0, 4.0, 8.0, 9.0, 12.0]
spacing_radius: 0.3            # r, m
k_region: 1.0                  # k_l
k_spacing: 1.0                 # k_ij
region:
  shape: ring
  a: 1.2                       # outer semi-axis along y1, m
  b: 2.7                       # outer semi-axis along y2, m
  c: 0.5                       # hole semi-axis along y1, m
  d: 2.0                       # hole semi-axis along y2, m
motion:
  start: [0.0, 0.0]            # x_o(0), m
  velocity: [1.0, 0.0]         # x_o(t) = (t, 0)
  theta:                       # 0 on [0,2], 0→π/2 on [2,4], π/2 on [4,8], π/2→0 on [8,10], 0 on [10,12]
    knots: [[2.0, 0.0], [4.0, 1.5707963267948966], [8.0, 1.5707963267948966], [10.0, 0.0]]
    ramp: quintic              # (chosen) the paper gives end points only; "linear" is paper-literal
  s1:
    knots: [[0.0, 1.0]]        # no scaling
  s2:
    knots: [[0.0, 1.0]]
obstacle:
  kind: tunnel
  x_min: 5.5                   # wall slab x1 ∈ [5.5, 6.0], m
  x_max: 6.0
  opening: 1.5                 # (chosen) gap |x2| < 1.5 m
  extent: 5.0                  # (chosen) walls reach |x2| = 5 m
controller:                    # the paper's gains, used by the analytic baseline
  K_s: 1.0
  k_p: 100.0
  gamma: 15.0
  alpha: 5.0
  L: [0.05, 0.05]              # (chosen, authors' journal work)
  theta_hat0: [0.5, 0.0]       # (chosen) initial (M̂, β̂)
robot:
  radius: 0.05                 # (chosen) m
  mass: 1.0                    # (chosen) kg
  damping: 0.5                 # (chosen) N·s/m
start:
  kind: hex                    # (chosen) jittered hexagonal packing inside the region at t = 0
  jitter: 0.1
