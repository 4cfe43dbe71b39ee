# Learning level 4: the paper's tunnel_ellipse for learners: level 1 with the rotating ellipse and the tunnel.
extends: level1_translating
name: level4_tunnel
description: learning level 4, tunnel_ellipse (10 robots, learner interface)
duration: 12.0
snapshots: [0.0, 3.0, 4.0, 8.0, 9.0, 12.0]
region: {shape: ellipse, a: 1.0, b: 2.25}
motion:
  theta:
    knots: [[2.0, 0.0], [4.0, 1.5707963267948966], [8.0, 1.5707963267948966], [10.0, 0.0]]
obstacle: {kind: tunnel, x_min: 5.5, x_max: 6.0, opening: 1.5}
