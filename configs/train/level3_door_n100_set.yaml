# As level3_door_n100_ppo.yaml with a permutation-invariant input: Deep Sets over the neighbour
# slots (baselines.extractors.NeighborSetExtractor), the MLP on top. Observations are not normalised
# (the extractor reads the neighbour mask as 0/1; the learner's observation is of order one).
scenario: level3_door
algo: ppo
total_timesteps: 5000000
num_swarms: 4
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
normalize: true
normalize_obs: false
extractor: neighbor_set
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
hyperparams:
  n_steps: 32
  batch_size: 1280
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
