# Paper, section III, fourth simulation: the tunnel_ellipse run with a ring region (an ellipse
# with an elliptic hole: f1 = y1²/a² + y2²/b² − 1, f2 = 1 − y1²/c² − y2²/d²).
extends: tunnel_ellipse
name: tunnel_ring
description: ring (outer 1.2 × 2.7 m, hole 0.5 × 2.0 m) turns by π/2 to pass a tunnel at x1 = 5.5..6 m
region:
  shape: ring
  a: 1.2                         # outer semi-axis along y1, m
  b: 2.7                         # outer semi-axis along y2, m
  c: 0.5                         # hole semi-axis along y1, m
  d: 2.0                         # hole semi-axis along y2, m
