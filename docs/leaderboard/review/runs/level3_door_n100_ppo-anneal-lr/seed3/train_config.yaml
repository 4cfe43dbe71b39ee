scenario: level3_door
algo: ppo
total_timesteps: 5000000
seed: 3
num_swarms: 8
mixed_sizes: null
workers: 1
env:
  num_robots: 100
train_env:
  duration: 16.0
  start_time:
  - 0.0
  - 0.0
stagger: false
curriculum: []
normalize: true
normalize_obs: null
normalize_until: null
extractor: flat
extractor_kwargs: {}
residual: false
residual_scale: 0.25
hyperparams:
  n_steps: 32
  batch_size: 6400
  n_epochs: 3
  learning_rate: 3.469304158625956e-05
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 1.7925622291236667e-05
  clip_range: 0.3
  policy_kwargs:
    log_std_init: -0.1947514486888557
checkpoint_every: 1000000
policy_net:
- 128
- 128
imitation:
  rounds: 10
  beta: 0.5
  epochs: 2
  batch_size: 2048
  learning_rate: 0.001
  max_updates: 4000
init_from: null
init_log_std: null
std_schedule:
  final: 0.1
  fraction: 1.0
lr_schedule:
  final: 0.0
  fraction: 1.0
family: ppo-anneal-lr
# tuning: added to this record on 2026-12-24 for the board's search cell; the run trained with tuning: null
# (training never reads it). Its hyperparameters are ppo-tuned's search's trial 23, then three keys probed.
tuning:
  trials: 40
  agent_steps_per_trial: 2000000
  validation_seeds:
  - 500
  - 507
  score: 0.539118
  trial: 23
  study: ppo_level3_door_n100_2000k
  probed:
  - train_env.duration
  - std_schedule
  - lr_schedule
