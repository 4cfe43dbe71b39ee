# Stage 1 of imitation+ppo (configs/train/level4_tunnel_imitation_ppo.yaml): DAgger for half the budget.
# imitation of the analytic controller (DAgger), into PPO's MLP: level 4 (tunnel_ellipse for learners) with its 10 robots, at PPO's N = 10 budget.
scenario: level4_tunnel
algo: imitation                    # DAgger on the controller's reference velocity (baselines.imitation)
normalize: false
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
total_timesteps: 1500000            # the first half of imitation+ppo's 3 M
num_swarms: 32                     # 320 robots per step
train_env: {duration: 4.0, start_time: [0.0, 8.0]}
