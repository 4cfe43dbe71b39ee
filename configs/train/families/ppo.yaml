# PPO from scratch over the flat observation (SB3's MlpPolicy), one policy shared by every robot: the board's
# configuration before the searches of 2026-12-22 (its 0.18-0.37 rows at N = 100), untuned: SB3's initial
# action std of 1, 4 swarms, 32-step rollouts, 4 s windows. `ppo-tuned` is the same family after its search.
algo: ppo
normalize: true
policy_net: [64, 64]
train_env: {duration: 4.0}          # a window anywhere in the episode it fits in
hyperparams: {n_steps: 32, batch_size: 1280, n_epochs: 5, learning_rate: 0.0003, gamma: 0.98, gae_lambda: 0.95,
              ent_coef: 0.0}
sizes:
  10: {total_timesteps: 3000000, num_swarms: 32, hyperparams: {batch_size: 1024}}
  100: {total_timesteps: 5000000, num_swarms: 4}
  mixed: {total_timesteps: 5000000, mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}, hyperparams: {batch_size: 2304}}
