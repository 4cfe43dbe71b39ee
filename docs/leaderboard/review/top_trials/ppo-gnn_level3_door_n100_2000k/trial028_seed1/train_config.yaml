scenario: level3_door
algo: ppo
total_timesteps: 5000000
seed: 1
num_swarms: 16
mixed_sizes: null
workers: 1
env:
  num_robots: 100
train_env:
  duration: 2.0
  start_time:
  - 0.0
  - 14.0
stagger: false
curriculum: []
normalize: true
normalize_obs: false
normalize_until: null
extractor: neighbor_graph
extractor_kwargs:
  hidden: 32
  layers: 2
residual: false
residual_scale: 0.25
hyperparams:
  n_steps: 16
  batch_size: 1600
  n_epochs: 5
  learning_rate: 0.0009894768993727497
  gamma: 0.98
  gae_lambda: 0.98
  ent_coef: 9.627416731747522e-05
  clip_range: 0.1
  policy_kwargs:
    log_std_init: -0.7292035865342021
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
std_schedule: null
lr_schedule: null
family: ppo-gnn
tuning: null
