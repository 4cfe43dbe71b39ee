# BenchMARL 1.5.2 (ippo), written by scripts/benchmarl_runs.py
scenario: level3_door
algo: ippo
total_timesteps: 5040000
seed: 4
num_swarms: 4
lr: 0.0003
share_param_critic: True
env: {num_robots: 100}
