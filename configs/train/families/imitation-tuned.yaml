# DAgger of the controller's velocity field (as imitation.yaml) with the configuration its search chose on the
# validation seeds: 40 trials of 2 M agent-steps on L3 at N = 100, each scored by the mean formation_score over
# seeds 500-507 (python -m baselines.tuning learner --family imitation --trials 40 --trial-steps 2000000
# --episodes 8; the study is docs/leaderboard/review/tuning/imitation_level3_door_n100_2000k.db). Trial 21
# scored 0.761 there. Each agent-step is one expert label. Searched on L3 only.
algo: imitation
normalize: false
policy_net: [256, 256]
imitation: {rounds: 10, beta: 0.3057831749717822, epochs: 2, batch_size: 2048, learning_rate: 0.0009370588498955639,
            max_updates: 4000}
train_env: {duration: 2.0}          # 2 s windows anywhere in the episode
tuning: {trials: 40, agent_steps_per_trial: 2000000, validation_seeds: [500, 507], score: 0.761392, trial: 21,
         study: imitation_level3_door_n100_2000k}
sizes:
  100: {total_timesteps: 5000000, num_swarms: 16}
