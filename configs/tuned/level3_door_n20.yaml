# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level3_door
num_robots: 20
analytic:
  controller:
    K_s: 12.242501828823887
    k_p: 658.3826404873649
    gamma: 189.4119143096982
    alpha: 3.3778059826987366
    L:
    - 0.1756257505520441
    - 0.1756257505520441
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.96672
    default_score: 0.77657
    collisions_per_robot: 0.20625000000000002
    study: analytic_level3_door_n20
    sampler: optuna TPE, seed 0
