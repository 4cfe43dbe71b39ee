# BenchMARL 1.5.2 (mappo), written by scripts/benchmarl_runs.py
scenario: level3_door
algo: mappo
total_timesteps: 5040000
seed: 0
num_swarms: 4
lr: 0.0003
share_param_critic: False
env: {num_robots: 100}
