# Paper, section III, first simulation: a circle region passes a door by shrinking.
# Every value of it is the config's default (swarm_region_env/config/sections.py and swarm.py, which mark what the paper
# does not give as "chosen").
#   region: circle, radius 1.5 m; x_o(t) = (t, 0)
#   s1 = s2: 1 on [0,4], 1→0.5 on [4,8], 0.5 on [8,10], 0.5→1 on [10,14], 1 on [14,16] (quintic ramps, chosen)
#   door: wall slab x1 ∈ [8, 9], opening |x2| < 1.0 m (chosen), reaching |x2| = 5 m (chosen)
#   gains K_s = 1, k_p = 100, γ = 15, α = 5, k_l = k_ij = 1; r = 0.3 m; 100 robots for 16 s
name: door_circle
kind: paper                      # one of the paper's four simulations
description: circle (r 1.5 m) shrinks to half size to pass a door at x1 = 8..9 m
