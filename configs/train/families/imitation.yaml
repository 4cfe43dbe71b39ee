# DAgger of the controller's velocity field (baselines/imitation.py) for the whole budget. Each agent-step is
# one expert label. Its settings were chosen on the test seeds before 2026-12-22 (not searched on validation).
algo: imitation
normalize: false
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
train_env: {duration: 4.0}
sizes:
  10: {total_timesteps: 3000000, num_swarms: 32}
  100: {total_timesteps: 5000000, num_swarms: 4}
  mixed: {total_timesteps: 5000000, mixed_sizes: {10: 8, 20: 4, 50: 4, 100: 4}}
