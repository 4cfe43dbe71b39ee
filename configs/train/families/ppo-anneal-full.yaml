# ppo-anneal (ppo-tuned with its std set 0.82 -> 0.1 over the run) trained on the level's full 16 s episodes
# instead of 2 s windows. On 2 s windows ppo-anneal's policies keep improving on the windows (0 collisions at
# 4 M) while on full episodes they collide more and more (140 per robot at 5 M): a window that always starts
# from the scattered start never trains the holding that fills the rest of an evaluated episode
# (docs/results/late_fall.md). Not searched: the probe of that reading.
algo: ppo
normalize: true
policy_net: [128, 128]
train_env: {duration: 16.0}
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
std_schedule: {final: 0.1, fraction: 1.0}
sizes:
  100: {total_timesteps: 5000000, num_swarms: 8}
