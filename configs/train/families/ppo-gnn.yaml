# PPO over one round of graph attention on the neighbour graph (baselines/extractors.py,
# NeighborGraphExtractor): messages from each neighbour conditioned on the receiver, attention-weighted and
# max-pooled. Starts from the same untuned PPO settings as ppo.yaml; its search is tuning's `ppo-gnn` study.
algo: ppo
normalize: true
normalize_obs: false                # the extractor reads the neighbour mask as 0/1
extractor: neighbor_graph
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
train_env: {duration: 4.0}
hyperparams: {n_steps: 32, batch_size: 1280, n_epochs: 5, learning_rate: 0.0003, gamma: 0.98, gae_lambda: 0.95,
              ent_coef: 0.0}
sizes:
  10: {total_timesteps: 3000000, num_swarms: 32, hyperparams: {batch_size: 1024}}
  100: {total_timesteps: 5000000, num_swarms: 4}
  mixed: {total_timesteps: 5000000, mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}, hyperparams: {batch_size: 2304}}
