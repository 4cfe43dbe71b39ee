# imitation + PPO at its search's best (trial 40 of 40, 0.759 on validation seeds 500-507; the search is
# described in imitation_half-tuned.yaml, its first stage): PPO from the imitation_half-tuned run of the same
# level, size and seed for the other half of the budget, the cloned policy's std set to exp(-1.40) = 0.25.
# Raw observations, as the cloned policy learnt them. Searched on L3 only.
first: imitation_half-tuned
algo: ppo
init_log_std: -1.4028838101843522
normalize: true
normalize_obs: false
policy_net: [256, 256]
train_env: {duration: 4.0}          # 4 s windows anywhere in the episode
hyperparams: {n_steps: 64, batch_size: 12800, n_epochs: 5, learning_rate: 1.656574959603283e-05, gamma: 0.98,
              gae_lambda: 0.95, ent_coef: 6.729464000330058e-06, clip_range: 0.1}
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.758807, trial: 40,
         study: imitation+ppo_level3_door_n100_2000k}
sizes:
  100: {total_timesteps: 2500000, num_swarms: 16}
