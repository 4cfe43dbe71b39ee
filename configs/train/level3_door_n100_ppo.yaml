# PPO from scratch at the paper's size: level3_door with 100 robots (the level's geometry and the
# learner's speeds scaled to 100 robots), one MLP policy shared by every robot. Training episodes
# are 4 s windows starting at a random time of the schedule; evaluation runs the full 16 s from t = 0.
scenario: level3_door
algo: ppo
total_timesteps: 5000000           # agent-steps: the N = 100 budget of every learned family
num_swarms: 4                      # 400 robots per step
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
normalize: true
policy_net: [64, 64]
hyperparams:
  n_steps: 32                      # × 400 slots = 12,800 samples per update
  batch_size: 1280
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
