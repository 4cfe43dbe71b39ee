# PPO from scratch, Deep Sets over the neighbour slots, then an MLP, at the paper's size: level 4 (tunnel_ellipse for learners) with 100 robots (geometry and learner speeds
# scaled to 100), one policy shared by every robot; 4 s training windows at random schedule times.
scenario: level4_tunnel
algo: ppo
normalize: true
normalize_obs: false            # the extractor reads the neighbour mask as 0/1
extractor: neighbor_set           # Deep Sets over the neighbour slots (baselines.extractors)
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
total_timesteps: 5000000            # agent-steps: the N = 100 budget of every learned family
num_swarms: 4                      # 400 robots per step
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 8.0]}
hyperparams:
  n_steps: 32                      # × 400 slots = 12,800 samples per update
  batch_size: 1280
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
