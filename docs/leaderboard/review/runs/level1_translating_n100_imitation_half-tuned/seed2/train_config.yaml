scenario: level1_translating
algo: imitation
total_timesteps: 2500000
seed: 2
num_swarms: 16
mixed_sizes: null
workers: 1
env:
  num_robots: 100
train_env:
  duration: 8.0
  start_time:
  - 0.0
  - 0.0
stagger: false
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
  rounds: 20
  beta: 0.0477069234396752
  epochs: 1
  batch_size: 2048
  learning_rate: 0.0005559607056200975
  max_updates: 4000
init_from: null
init_log_std: null
std_schedule: null
lr_schedule: null
family: imitation_half-tuned
tuning:
  trials: 40
  agent_steps_per_trial: 2000000
  validation_seeds:
  - 500
  - 507
  score: 0.758807
  trial: 40
  study: imitation+ppo_level3_door_n100_2000k
