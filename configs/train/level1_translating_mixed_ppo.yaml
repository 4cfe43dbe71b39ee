# PPO from scratch, an MLP over the flat observation, one policy for every swarm size: level 1 (a translating circle) trained over mixed sizes
# (16 swarms of 10, 8 of 20, 4 of 50, 2 of 100 in one batch), evaluated at N = 10, 20, 50, 100 and 200.
scenario: level1_translating
algo: ppo
normalize: true
policy_net: [64, 64]
total_timesteps: 5000000            # agent-steps: the N = 100 budget
mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}   # 720 robots per step
env: {num_robots: 100}            # the size it is evaluated at unless num_robots is set
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
hyperparams:
  n_steps: 32                      # × 720 slots = 23,040 samples per update
  batch_size: 2304
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
