# PPO from scratch, Deep Sets over the neighbour slots, then an MLP: level 1 (a translating circle) with its 10 robots, at PPO's N = 10 budget.
scenario: level1_translating
algo: ppo
normalize: true
normalize_obs: false            # the extractor reads the neighbour mask as 0/1
extractor: neighbor_set           # Deep Sets over the neighbour slots (baselines.extractors)
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
total_timesteps: 3000000            # agent-steps: the N = 10 budget of every learned family
num_swarms: 32                     # 320 robots per step
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
hyperparams:
  n_steps: 32                      # × 320 slots = 10,240 samples per update
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
