# The first stage of imitation_ppo: DAgger (as imitation.yaml) for half the budget.
algo: imitation
normalize: false
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
train_env: {duration: 4.0}
sizes:
  10: {total_timesteps: 1500000, num_swarms: 32}
  100: {total_timesteps: 2500000, num_swarms: 4}
  mixed: {total_timesteps: 2500000, mixed_sizes: {10: 8, 20: 4, 50: 4, 100: 4}}
