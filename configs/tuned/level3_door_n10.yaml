# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level3_door
num_robots: 10
analytic:
  controller:
    K_s: 77.83140911235314
    k_p: 853.2586347343358
    gamma: 161.34669234067613
    alpha: 0.729186151547203
    L:
    - 0.001294590959238524
    - 0.001294590959238524
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.953501
    default_score: 0.733983
    collisions_per_robot: 0.0
    study: analytic_level3_door_n10
    sampler: optuna TPE, seed 0
