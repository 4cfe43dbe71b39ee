# Imitation of the analytic controller at the paper's size: level3_door with 100 robots, DAgger on the
# controller's reference velocity ẋ_r (baselines.imitation) into PPO's MLP, at PPO's agent-step budget.
# Raw observations (the learner's are of order one); the model is saved as a PPO model.
scenario: level3_door
algo: imitation
total_timesteps: 5000000
num_swarms: 4
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
normalize: false
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
