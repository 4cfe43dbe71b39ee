"""What the analytic baseline meets on each paper scenario (default config), from 20 seeds.

Derived by ``python scripts/sweep.py --seeds 20 --derive-bounds`` from the distribution over seeds
0–19 (not from one run): an upper bound is 1.25 × the worst seed (two significant digits, up), a
lower bound the worst seed − 0.05, a count the worst seed + 1 (walls) or 0 (collisions). The windowed
values are the worst of each episode's last 2 s: in the door scenarios they catch a late
rearrangement of robots at packing capacity; the tunnels end 2 s after their rotation stops, so there
they are the settling itself. Used by tests/test_paper_scenarios.py and scripts/sweep.py.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Bounds:
    window_max_s: float  # max‖s‖ over the last 2 s ≤
    window_max_delta_eps: float  # max‖Δε‖ over the last 2 s ≤
    within_tolerance: float  # final fraction within 2 cm ≥
    strictly_inside: float  # final fraction strictly inside ≥
    final_min_distance: float  # final min distance / (r·s) ≥
    episode_min_distance: float  # min distance / (r·s) over the episode ≥
    wall_contacts: int  # ≤ (robot–wall contacts that began)
    peak_force: float  # N ≤

    def check(self, m: dict) -> list[str]:
        """The bounds an episode summary (metrics names) misses, as readable strings; empty if none."""
        misses = []
        for name, key, upper in [("window_max_s", "window_max_s", True),
                                 ("window_max_delta_eps", "window_max_delta_eps", True),
                                 ("within_tolerance", "final_fraction_inside", False),
                                 ("strictly_inside", "final_fraction_strictly_inside", False),
                                 ("final_min_distance", "final_min_pair_distance_over_rs", False),
                                 ("episode_min_distance", "min_pair_distance_over_rs", False),
                                 ("wall_contacts", "wall_contacts", True),
                                 ("peak_force", "peak_force", True)]:
            bound, value = getattr(self, name), m[key]
            if (value > bound) if upper else (value < bound):
                misses.append(f"{key} = {value:.4g} {'>' if upper else '<'} {bound:g}")
        if m["collisions"] > 0:
            misses.append(f"collisions = {m['collisions']} > 0")
        return misses


# Worst of seeds 0–19 at the default 2 ms step (the README's sweep), before the margins:
#   door_circle     window ‖s‖ 0.083, ‖Δε‖ 0.017, strictly 75 %, final min 0.92, ever 0.60, walls 0, 35 N
#   door_square     0.28, 0.044, 73 %, 0.87, 0.63, 0, 63 N
#   tunnel_ellipse  0.74, 0.22, 74 %, 0.94, 0.62, 0, 58 N
#   tunnel_ring     0.83, 0.20, 64 %, 0.97, 0.69, 2, 105 N
BOUNDS: dict[str, Bounds] = {
    "door_circle": Bounds(0.11, 0.022, 0.95, 0.7, 0.87, 0.55, 1, 44),
    "door_square": Bounds(0.36, 0.056, 0.95, 0.68, 0.82, 0.58, 1, 79),
    "tunnel_ellipse": Bounds(0.93, 0.28, 0.95, 0.69, 0.89, 0.57, 1, 73),
    # The ring grazes the tunnel corner (5.5, −1.5) in about half the seeds: during the rotation
    # robots lag up to 7 cm outside it while its 2.7 m tip sweeps past x1 = 5.5.
    "tunnel_ring": Bounds(1.1, 0.26, 0.95, 0.59, 0.92, 0.64, 3, 140),
}
