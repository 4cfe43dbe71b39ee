# Residual PPO on door_circle: the learned action is added to the analytic controller's
# (scaled by residual_scale), so learning starts from the reference behaviour.
scenario: door_circle
algo: ppo
total_timesteps: 10000000       # agent-steps (100 robots × 100,000 env steps, 12.5 episodes)
seed: 0
n_envs: 1
env: {}                         # the default door_circle: 2 ms control period, as the baseline
residual: true
residual_scale: 0.05            # learned action ≤ 10 N on top of the controller's
normalize: true
checkpoint_every: 2000000
policy_net: [64, 64]
hyperparams:
  n_steps: 128                  # × 100 robots = 12,800 samples per update
  batch_size: 3200
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.99
  ent_coef: 0.0
