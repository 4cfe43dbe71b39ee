scenario: level0_static
algo: ppo
total_timesteps: 1000000
seed: 2
num_swarms: 32
workers: 1
env: {}
train_env:
  duration: 4.0
curriculum: []
normalize: true
residual: false
residual_scale: 0.25
hyperparams:
  n_steps: 32
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
checkpoint_every: 1000000
policy_net:
- 64
- 64
