# Paper, section III, second simulation: a square region passes a door by shrinking.
# Values not in the paper are marked (chosen); see ../shared/paper/RECONSTRUCTION.md.
name: door_square
description: square (side 2.8 m) shrinks to half size to pass a door at x1 = 8..9 m
num_robots: 100
duration: 16.0
snapshots: [0.0, 4.0, 8.0, 10.0, 14.0, 16.0]
spacing_radius: 0.3            # r, m
k_region: 1.0                  # k_l
k_spacing: 1.0                 # k_ij
region:
  shape: square
  half_side: 1.4              # m (side 2.8); two slabs f1 = y1² − c², f2 = y2² − c² (chosen)
motion:
  start: [0.0, 0.0]            # x_o(0), m
  velocity: [1.0, 0.0]         # x_o(t) = (t, 0)
  theta:
    knots: [[0.0, 0.0]]        # no rotation
  s1:                          # 1 on [0,4], 1→0.5 on [4,8], 0.5 on [8,10], 0.5→1 on [10,14], 1 on [14,16]
    knots: [[4.0, 1.0], [8.0, 0.5], [10.0, 0.5], [14.0, 1.0]]
    ramp: quintic              # (chosen) the paper gives end points only; "linear" is paper-literal
  s2:
    knots: [[4.0, 1.0], [8.0, 0.5], [10.0, 0.5], [14.0, 1.0]]
    ramp: quintic
obstacle:
  kind: door
  x_min: 8.0                   # wall slab x1 ∈ [8, 9], m
  x_max: 9.0
  opening: 1.0                 # (chosen) gap |x2| < 1.0 m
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
