# Stage 1 of imitation+ppo (configs/train/level1_translating_n100_imitation_ppo.yaml): DAgger for half the budget.
# imitation of the analytic controller (DAgger), into PPO's MLP, at the paper's size: level 1 (a translating circle) with 100 robots (geometry and learner speeds
# scaled to 100), one policy shared by every robot; 4 s training windows at random schedule times.
scenario: level1_translating
algo: imitation                    # DAgger on the controller's reference velocity (baselines.imitation)
normalize: false
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
total_timesteps: 2500000            # the first half of imitation+ppo's 5 M
num_swarms: 4                      # 400 robots per step
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
