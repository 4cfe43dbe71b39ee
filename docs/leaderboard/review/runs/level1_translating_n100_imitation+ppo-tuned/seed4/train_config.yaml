scenario: level1_translating
algo: ppo
total_timesteps: 2500000
seed: 4
num_swarms: 16
mixed_sizes: null
workers: 1
env:
  num_robots: 100
train_env:
  duration: 4.0
  start_time:
  - 0.0
  - 4.0
stagger: false
curriculum: []
normalize: true
normalize_obs: false
normalize_until: null
extractor: flat
extractor_kwargs: {}
residual: false
residual_scale: 0.25
hyperparams:
  n_steps: 64
  batch_size: 12800
  n_epochs: 5
  learning_rate: 1.656574959603283e-05
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 6.729464000330058e-06
  clip_range: 0.1
checkpoint_every: 1000000
policy_net:
- 256
- 256
imitation:
  rounds: 10
  beta: 0.5
  epochs: 2
  batch_size: 2048
  learning_rate: 0.001
  max_updates: 4000
init_from: runs/scale/level1_translating_n100_imitation_half-tuned/seed4/model.zip
init_log_std: -1.4028838101843522
std_schedule: null
lr_schedule: null
family: imitation+ppo-tuned
tuning:
  trials: 40
  agent_steps_per_trial: 2000000
  validation_seeds:
  - 500
  - 507
  score: 0.758807
  trial: 40
  study: imitation+ppo_level3_door_n100_2000k
