# Residual PPO as door_circle_residual.yaml, with little exploration noise (σ = e^-3 of the
# ±10 N residual, about 0.5 N) and a smaller learning rate: the first run's σ ≈ 1 made the
# swarm collide while learning.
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
  n_steps: 128
  batch_size: 3200
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.99
  ent_coef: 0.0
  policy_kwargs: {net_arch: [64, 64], log_std_init: -3.0}
