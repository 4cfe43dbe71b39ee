# PPO over the neighbour graph (as ppo-gnn.yaml) with the configuration its search chose on the validation
# seeds: 40 trials of 2 M agent-steps on L3 at N = 100 (41 complete, two workers), each scored by the mean
# formation_score over seeds 500-507 (python -m baselines.tuning learner --family ppo-gnn --trials 40
# --trial-steps 2000000 --episodes 8; the study is docs/leaderboard/review/tuning/ppo-gnn_level3_door_n100_2000k.db).
# Trial 45 scored 0.676 there with 0.001 collisions per robot. Searched on L3 only; no record runs yet.
algo: ppo
normalize: true
normalize_obs: false                # the extractor reads the neighbour mask as 0/1
extractor: neighbor_graph
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
train_env: {duration: 4.0}          # 4 s windows anywhere in the episode
hyperparams: {n_steps: 64, batch_size: 3200, n_epochs: 10, learning_rate: 0.0009873327410821553, gamma: 0.98,
              gae_lambda: 0.9, ent_coef: 4.828588838582615e-05, clip_range: 0.2,
              policy_kwargs: {log_std_init: -0.9612162144378504}}
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.676062, trial: 45,
         study: ppo-gnn_level3_door_n100_2000k}
sizes:
  100: {total_timesteps: 5000000, num_swarms: 8}
