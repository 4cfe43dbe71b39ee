# PPO from scratch, one policy shared by every robot, on level1_translating (10 robots, learner interface).
# Training episodes are 4 s windows starting at a random time of the schedule (decorrelated batches
# of 32 swarms); evaluation runs the level's full episodes from t = 0 on held-out seeds.
scenario: level1_translating
algo: ppo
total_timesteps: 3000000             # agent-steps; at 1 M collisions are still 0.4–0.6 per robot (L2–L3 curves: 0.03 after 1 M)
num_swarms: 32                    # 320 robots per step
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
normalize: true
policy_net: [64, 64]
hyperparams:
  n_steps: 32                     # × 320 slots = 10,240 samples per update
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
