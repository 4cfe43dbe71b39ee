# The first stage of imitation+ppo-tuned: DAgger of the controller's velocity field (as imitation_half.yaml)
# with the keys imitation + PPO's search chose for its first stage on the validation seeds: 40 trials of 2 M
# agent-steps (1 M DAgger + 1 M PPO) on L3 at N = 100, each scored by the mean formation_score of the second
# stage's model over seeds 500-507 (python -m baselines.tuning learner --family imitation+ppo --trials 40
# --trial-steps 2000000 --episodes 8; the study is docs/leaderboard/review/tuning/imitation+ppo_level3_door_n100_2000k.db).
# Trial 40 scored 0.759 there. Half of the record budget, as imitation_half; each agent-step is one expert label.
algo: imitation
normalize: false
policy_net: [256, 256]
imitation: {rounds: 20, beta: 0.0477069234396752, epochs: 1, batch_size: 2048, learning_rate: 0.0005559607056200975,
            max_updates: 4000}
train_env: {duration: 16.0}         # the level's whole episode
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.758807, trial: 40,
         study: imitation+ppo_level3_door_n100_2000k}
sizes:
  100: {total_timesteps: 2500000, num_swarms: 16}
