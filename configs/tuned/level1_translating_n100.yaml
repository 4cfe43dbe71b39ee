# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level1_translating
num_robots: 100
analytic:
  controller:
    K_s: 63.16838374184839
    k_p: 801.6159935562977
    gamma: 29.108923860313407
    alpha: 4.051385013554306
    L:
    - 0.00261841012970538
    - 0.00261841012970538
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.782908
    default_score: 0.710475
    collisions_per_robot: 0.16499999999999998
    study: analytic_level1_translating_n100
    sampler: optuna TPE, seed 0
analytic-velocity:
  gain: 5.0
  tuning:
    trials: 30
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.711027
    default_score: 0.711027
    collisions_per_robot: 0.16499999999999998
    study: analytic-velocity_level1_translating_n100
    sampler: optuna TPE, seed 0
analytic@level:
  controller:
    K_s: 28.40042378561051
    k_p: 169.06626608799135
    gamma: 16.033834812353383
    alpha: 4.739059057394075
    L:
    - 0.020284299947242963
    - 0.020284299947242963
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.76097
    default_score: 0.691771
    collisions_per_robot: 0.47875
    study: analytic@level_level1_translating_n100
    sampler: optuna TPE, seed 0
    control_dt: 0.02
