scenario: level3_door
algo: ppo
total_timesteps: 20000000
seed: 0
num_swarms: 8
mixed_sizes: null
workers: 1
env:
  num_robots: 100
train_env:
  duration: 4.0
  start_time:
  - 0.0
  - 12.0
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
  n_steps: 64
  batch_size: 3200
  n_epochs: 10
  learning_rate: 0.0009873327410821553
  gamma: 0.98
  gae_lambda: 0.9
  ent_coef: 4.828588838582615e-05
  clip_range: 0.2
  policy_kwargs:
    log_std_init: -0.9612162144378504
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
lr_schedule:
  final: 0.0
  fraction: 1.0
family: ppo-gnn-tuned
tuning:
  trials: 40
  agent_steps_per_trial: 2000000
  validation_seeds:
  - 500
  - 507
  score: 0.676062
  trial: 45
  study: ppo-gnn_level3_door_n100_2000k
