# Smoke: PPO from scratch on level 0 (gather 10 robots into a static circle, learner interface).
# Trains in a few minutes on 2 cores; tests/test_learning.py runs a shorter version.
scenario: level0_static
algo: ppo
total_timesteps: 600000           # agent-steps
num_swarms: 32                    # 320 robots per step
train_env: {duration: 4.0}        # 200-step training episodes; evaluation uses the level's 8 s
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
