# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level3_door
num_robots: 50
analytic:
  controller:
    K_s: 23.84979882347713
    k_p: 580.3661754844721
    gamma: 184.07942007923555
    alpha: 2.408329813285015
    L:
    - 0.07581631996328815
    - 0.07581631996328815
  tuning:
    trials: 61
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.886558
    default_score: 0.769515
    collisions_per_robot: 0.12
    study: analytic_level3_door_n50
    sampler: optuna TPE, seed 0
