# Plain PPO from scratch on a curriculum: hold a static region, then translate, then the full
# door_circle scenario. Every robot is a sample of one shared policy.
scenario: door_circle
algo: ppo
total_timesteps: 10000000       # agent-steps
seed: 0
n_envs: 1
env: {}                         # the default 2 ms control period
curriculum:
  - fraction: 0.3
    overrides: {duration: 4.0, motion: {velocity: [0.0, 0.0]}}
  - fraction: 0.3
    overrides: {duration: 6.0}
  - fraction: 0.4
    overrides: {}
normalize: true
checkpoint_every: 2000000
policy_net: [64, 64]
hyperparams:
  n_steps: 128
  batch_size: 3200
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.99
