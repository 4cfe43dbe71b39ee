# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level3_door
num_robots: 200
analytic:
  controller:
    K_s: 20.30221609282943
    k_p: 194.86190707046268
    gamma: 48.357296112926775
    alpha: 23.055388799994063
    L:
    - 0.004180128757188164
    - 0.004180128757188164
  tuning:
    trials: 61
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.766827
    default_score: 0.695567
    collisions_per_robot: 0.6018749999999999
    study: analytic_level3_door_n200
    sampler: optuna TPE, seed 0
