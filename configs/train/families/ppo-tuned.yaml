# PPO from scratch over the flat observation (as ppo.yaml), with the configuration its search chose on the
# validation seeds: 40 trials of 2 M agent-steps on L3 at N = 100, each scored by the mean formation_score
# over seeds 500-507 (python -m baselines.tuning learner --family ppo --trials 40 --trial-steps 2000000
# --episodes 8; the study is docs/leaderboard/review/tuning/ppo_level3_door_n100_2000k.db). Trial 23 scored
# 0.539 there. The same configuration is used on every level and size (it was searched on L3 only).
algo: ppo
normalize: true
policy_net: [128, 128]
train_env: {duration: 2.0}          # 2 s windows anywhere in the episode
hyperparams:
  n_steps: 32
  batch_size: 6400                  # a quarter of the 8 × 100 × 32 rollout
  n_epochs: 3
  learning_rate: 3.469304158625956e-05
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 1.7925622291236667e-05
  clip_range: 0.3
  policy_kwargs: {log_std_init: -0.1947514486888557}   # std 0.82 on the normalised action
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.539118, trial: 23,
         study: ppo_level3_door_n100_2000k}
sizes:
  100: {total_timesteps: 5000000, num_swarms: 8}
  10: {total_timesteps: 3000000, num_swarms: 64}
