# BenchMARL 1.5.2 (mappo), written by scripts/benchmarl_runs.py
family: mappo-bm-norm
scenario: level3_door
algo: mappo
total_timesteps: 5400000
seed: 0
num_swarms: 10
lr: 5.0e-05
gamma: 0.99
frames_per_batch: 6000
minibatch_iters: 45
minibatch_size: 400
benchmarl_defaults: true
normalize_reward: true
share_param_critic: true
env:
  num_robots: 100
