# ppo-anneal-full (ppo-tuned's search result on the level's full 16 s episodes, its std set 0.82 -> 0.1 over
# the run) with its learning rate annealed linearly to 0 over the run as well (lr_schedule). Chosen on the
# validation seeds 500-507 (three training seeds): with the constant rate every run peaks at 3 M and falls
# (0.349-0.442 at 5 M); annealed, each is at or near its best at 5 M (0.495-0.562) (docs/results/late_fall.md,
# reading 10). The schedule does not remove the fall (over 10 M the run falls from 4 M to 7 M); it stops the
# policy where the rate runs out, so a 5 M run ends near its best. Not searched beyond that one key.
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
lr_schedule: {final: 0.0, fraction: 1.0}
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.539118, trial: 23,
         study: ppo_level3_door_n100_2000k,        # ppo-tuned's search; then probes on validation seeds:
         probed: [train_env.duration, std_schedule, lr_schedule]}
sizes:
  100: {total_timesteps: 5000000, num_swarms: 8}
