"""Bounds the analytic baseline meets at the end of each paper scenario (default config).

door_circle's are the issue's; the others were measured (README table,
``python -m baselines.reproduce --scenario all``) and set with margin. The tunnel
scenarios end 2 s after their rotation stops, so ‖s‖ is still settling there.
Used by tests/test_paper_scenarios.py and scripts/sweep.py.
"""

# scenario: (max‖s‖, max‖Δε‖, min dist/(r·s), within 2 cm, strictly inside, wall contacts)
BOUNDS: dict[str, tuple[float, float, float, float, float, int]] = {
    "door_circle": (0.05, 0.02, 0.8, 0.95, 0.7, 0),
    "door_square": (0.05, 0.02, 0.8, 0.95, 0.7, 0),
    "tunnel_ellipse": (0.2, 0.03, 0.8, 0.95, 0.7, 0),
    # One robot grazes the tunnel's corner (5.5, −1.5) at t ≈ 3.17 s for 8 ms: during the
    # rotation robots lag up to 7 cm outside the ring, whose 2.7 m tip sweeps past x1 = 5.5.
    "tunnel_ring": (0.25, 0.03, 0.8, 0.95, 0.5, 1),
}
