# PPO from scratch, Deep Sets over the neighbour slots, then an MLP, one policy for every swarm size: level 3 (door_circle for learners) trained over mixed sizes
# (16 swarms of 10, 8 of 20, 4 of 50, 2 of 100 in one batch), evaluated at N = 10, 20, 50, 100 and 200.
scenario: level3_door
algo: ppo
normalize: true
normalize_obs: false            # the extractor reads the neighbour mask as 0/1
extractor: neighbor_set           # Deep Sets over the neighbour slots (baselines.extractors)
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
total_timesteps: 5000000            # agent-steps: the N = 100 budget
mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}   # 720 robots per step
env: {num_robots: 100}            # the size it is evaluated at unless num_robots is set
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
hyperparams:
  n_steps: 32                      # × 720 slots = 23,040 samples per update
  batch_size: 2304
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
