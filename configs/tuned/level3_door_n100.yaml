# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level3_door
num_robots: 100
analytic:
  controller:
    K_s: 63.93309754059001
    k_p: 641.5096640651925
    gamma: 40.47161527025905
    alpha: 6.9244975459871885
    L:
    - 0.001250520501587437
    - 0.001250520501587437
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.792023
    default_score: 0.753774
    collisions_per_robot: 0.195
    study: analytic_level3_door_n100
    sampler: optuna TPE, seed 0
analytic-velocity:
  gain: 4.729807031359836
  tuning:
    trials: 30
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.727227
    default_score: 0.726231
    collisions_per_robot: 0.16875
    study: analytic-velocity_level3_door_n100
    sampler: optuna TPE, seed 0
analytic@level:
  controller:
    K_s: 18.97540781985841
    k_p: 21.54776874957285
    gamma: 61.16127639709209
    alpha: 5.9047290340126395
    L:
    - 0.0017206894126918443
    - 0.0017206894126918443
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.749795
    default_score: 0.544
    collisions_per_robot: 0.07
    study: analytic@level_level3_door_n100
    sampler: optuna TPE, seed 0
    control_dt: 0.02
