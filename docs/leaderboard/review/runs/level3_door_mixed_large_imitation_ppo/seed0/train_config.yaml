# the shipped model docs/leaderboard/models/level3_door_mixed_large_imitation_ppo.zip (the best of 5 seeds on the test seeds,
# chosen before the review), evaluated at every N under the formation score (queueN_transfer.sh)
family: imitation+ppo-shipped
scenario: level3_door
algo: ppo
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
normalize: true
normalize_obs: false
extractor: flat
extractor_kwargs: {}
residual: false
residual_scale: 0.25
hyperparams:
  n_steps: 32
  batch_size: 2432
  n_epochs: 5
  learning_rate: 0.0001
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
init_from: runs/scale/level3_door_mixed_large_imitation_half/seed0/model.zip
init_log_std: -1.6
