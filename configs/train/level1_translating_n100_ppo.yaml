# PPO from scratch, an MLP over the flat observation, at the paper's size: level 1 (a translating circle) with 100 robots (geometry and learner speeds
# scaled to 100), one policy shared by every robot; 4 s training windows at random schedule times.
scenario: level1_translating
algo: ppo
normalize: true
policy_net: [64, 64]
total_timesteps: 5000000            # agent-steps: the N = 100 budget of every learned family
num_swarms: 4                      # 400 robots per step
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
hyperparams:
  n_steps: 32                      # × 400 slots = 12,800 samples per update
  batch_size: 1280
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
