# PPO over the neighbour graph at its search's best (ppo-gnn-tuned, trial 45) with two changes chosen on
# validation seeds 500-507 (docs/results/gnn.md): the crowding indicator of its reward graded over the score's
# five spacings (interface.reward.formation_spacings) and its learning rate annealed linearly to 0 over the
# run, trained 20 M agent-steps. One probe (training seed 0) scored 0.713, 0.694, 0.700 and 0.676 at 5, 10, 15
# and 20 M where ppo-gnn-tuned fell to 0.431 at 20 M. Record runs (5 seeds, final models): 0.690 [0.640, 0.712]
# on the test seeds, no collision (docs/results/gnn.md). The score is the level's own
# formation_score; only the learner's reward changes.
algo: ppo
normalize: true
normalize_obs: false                # the extractor reads the neighbour mask as 0/1
extractor: neighbor_graph
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
train_env: {duration: 4.0}          # 4 s windows anywhere in the episode
env: {interface: {reward: {formation_spacings: [0.8, 0.85, 0.9, 0.95, 1.0]}}}
lr_schedule: {final: 0.0}
hyperparams: {n_steps: 64, batch_size: 3200, n_epochs: 10, learning_rate: 0.0009873327410821553, gamma: 0.98,
              gae_lambda: 0.9, ent_coef: 4.828588838582615e-05, clip_range: 0.2,
              policy_kwargs: {log_std_init: -0.9612162144378504}}
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.676062, trial: 45,
         study: ppo-gnn_level3_door_n100_2000k,    # ppo-gnn-tuned's search; then four one-seed probes:
         probed: [interface.reward.formation_spacings, lr_schedule]}
sizes:
  100: {total_timesteps: 20000000, num_swarms: 8}
