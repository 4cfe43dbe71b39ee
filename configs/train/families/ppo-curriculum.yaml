# PPO from the reward alone (no expert), as ppo-tuned (its searched configuration, chosen on validation seeds
# 500-507 on L3 at N = 100), through a curriculum over the swarm size: 10, 20, 50, then 100 robots. Each
# stage keeps the 800 robots of ppo-tuned's 8 swarms of 100 stepped together (SB3 keeps one rollout buffer),
# so a small stage has more swarms; every size is its level scaled to N (the region, the walls and the speed
# bound follow num_robots), and the observation is the same per robot at every N. Its stages' shares are
# not searched: the first three sizes get a fifth of the budget each, N = 100 the last two fifths.
algo: ppo
normalize: true
policy_net: [128, 128]
train_env: {duration: 2.0}
hyperparams:
  n_steps: 32
  batch_size: 6400
  n_epochs: 3
  learning_rate: 3.469304158625956e-05
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 1.7925622291236667e-05
  clip_range: 0.3
  policy_kwargs: {log_std_init: -0.1947514486888557}
sizes:
  100:
    total_timesteps: 5000000
    num_swarms: 8
    curriculum:
      - {fraction: 0.2, overrides: {num_robots: 10}, num_swarms: 80}
      - {fraction: 0.2, overrides: {num_robots: 20}, num_swarms: 40}
      - {fraction: 0.2, overrides: {num_robots: 50}, num_swarms: 16}
      - {fraction: 0.4, overrides: {num_robots: 100}, num_swarms: 8}
