# PPO from the reward alone, as ppo-tuned (its searched configuration, chosen on validation seeds 500-507 on L3
# at N = 100), with its action std set by a schedule instead of learnt: from ppo-tuned's initial 0.82 to 0.1,
# linearly over the run (std_schedule). The probe of one reading of ppo-tuned's late fall: at its learning rate
# its learnt std only goes from 0.82 to 0.77 in 10 M agent-steps, and its mean action leaves the box (45 % of
# components at 10 M). With the std annealed the mean stays in the box, and the validation score falls all the
# same (0.49 at 2 M, 0.16 at 5 M): docs/results/late_fall.md. The final std (0.1) and the schedule's shape were
# set before any run, not searched.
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
std_schedule: {final: 0.1, fraction: 1.0}
sizes:
  100: {total_timesteps: 5000000, num_swarms: 8}
