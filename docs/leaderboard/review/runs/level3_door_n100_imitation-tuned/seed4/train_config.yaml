scenario: level3_door
algo: imitation
total_timesteps: 5000000
seed: 4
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
curriculum: []
normalize: false
normalize_obs: null
normalize_until: null
extractor: flat
extractor_kwargs: {}
residual: false
residual_scale: 0.25
hyperparams: {}
checkpoint_every: 1000000
policy_net:
- 256
- 256
imitation:
  rounds: 10
  beta: 0.3057831749717822
  epochs: 2
  batch_size: 2048
  learning_rate: 0.0009370588498955639
  max_updates: 4000
init_from: null
init_log_std: null
std_schedule: null
family: imitation-tuned
tuning:
  trials: 40
  agent_steps_per_trial: 2000000
  validation_seeds:
  - 500
  - 507
  score: 0.761392
  trial: 21
  study: imitation_level3_door_n100_2000k
