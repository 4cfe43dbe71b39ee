# written by python -m baselines.tuning (baselines/tuned.py reads it)
level: level4_tunnel
num_robots: 100
analytic:
  controller:
    K_s: 96.95171051538112
    k_p: 664.9983523386621
    gamma: 51.670251238399956
    alpha: 19.58448899215431
    L:
    - 0.005302813188980178
    - 0.005302813188980178
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.789872
    default_score: 0.684681
    collisions_per_robot: 0.51
    study: analytic_level4_tunnel_n100
    sampler: optuna TPE, seed 0
analytic-velocity:
  gain: 5.120329298494878
  tuning:
    trials: 30
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.728541
    default_score: 0.72724
    collisions_per_robot: 0.185
    study: analytic-velocity_level4_tunnel_n100
    sampler: optuna TPE, seed 0
analytic@level:
  controller:
    K_s: 23.042300564587997
    k_p: 166.75940366015297
    gamma: 22.907796616359345
    alpha: 6.320258072412904
    L:
    - 0.0204816062286509
    - 0.0204816062286509
  tuning:
    trials: 60
    seeds:
    - 500
    - 507
    episodes: 8
    score: 0.775918
    default_score: 0.576778
    collisions_per_robot: 0.6112500000000001
    study: analytic@level_level4_tunnel_n100
    sampler: optuna TPE, seed 0
    control_dt: 0.02
