scenario: level3_door
algo: ppo
total_timesteps: 5000000
seed: 1
num_swarms: 4
mixed_sizes: null
workers: 1
env:
  num_robots: 100
train_env:
  duration: 4.0
  start_time:
  - 0.0
  - 12.0
curriculum: []
normalize: true
normalize_obs: null
extractor: flat
extractor_kwargs: {}
residual: false
residual_scale: 0.25
hyperparams:
  n_steps: 32
  batch_size: 1280
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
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
family: ppo-pick-c1
tuning: null
picked_checkpoint: 2000000
picked_by:
  validation_episodes: 8
  scores:
    1000000: 0.335077
    2000000: 0.391146
    3000000: 0.272718
    4000000: 0.312968
    5000000: 0.318901
    5004800: 0.319001
  max_collisions_per_robot: 1.0
  collisions:
    1000000: 0.72
    2000000: 0.18
    3000000: 2.9638
    4000000: 0.4762
    5000000: 0.58
    5004800: 0.4675
