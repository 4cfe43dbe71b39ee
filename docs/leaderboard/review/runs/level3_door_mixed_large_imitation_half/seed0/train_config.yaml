scenario: level3_door
algo: imitation
total_timesteps: 2500000
seed: 0
num_swarms: 16
mixed_sizes:
  10: 8
  20: 4
  50: 4
  100: 4
workers: 1
env:
  num_robots: 100
train_env:
  duration: 4.0
  start_time:
  - 0.0
  - 12.0
curriculum: []
normalize: false
normalize_obs: null
extractor: flat
extractor_kwargs: {}
residual: false
residual_scale: 0.25
hyperparams: {}
checkpoint_every: 1000000
policy_net:
- 64
- 64
imitation:
  rounds: 10
  beta: 0.5
  epochs: 2
  batch_size: 2048
  learning_rate: 0.001
  max_updates: 4000
init_from: null
init_log_std: null
