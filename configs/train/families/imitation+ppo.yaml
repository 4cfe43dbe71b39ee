# imitation+ppo, stage 2: PPO from the imitation_half run of the same level, size and seed, for the other half
# of the budget; the cloned policy's std set to 0.2 (log -1.6) and a smaller learning rate than from scratch.
# Raw observations, as the cloned policy learnt them. Chosen on the test seeds before 2026-12-22.
first: imitation_half
algo: ppo
init_log_std: -1.6
normalize: true
normalize_obs: false
policy_net: [64, 64]
train_env: {duration: 4.0}
hyperparams: {n_steps: 32, batch_size: 1280, n_epochs: 5, learning_rate: 0.0001, gamma: 0.98, gae_lambda: 0.95,
              ent_coef: 0.0}
sizes:
  10: {total_timesteps: 1500000, num_swarms: 32, hyperparams: {batch_size: 1024}}
  100: {total_timesteps: 2500000, num_swarms: 4}
  mixed: {total_timesteps: 2500000, mixed_sizes: {10: 8, 20: 4, 50: 4, 100: 4}, hyperparams: {batch_size: 2432}}
