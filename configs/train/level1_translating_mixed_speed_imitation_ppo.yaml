# As level1_translating_mixed_imitation_ppo.yaml, with the learner's speed field (learner.observe_speed): the policy sees
# r / (10 v_max dt), how far its action carries at this swarm's size, so that one policy can scale its
# actions with N (the mixed-size student's actions ran 15 % large at N = 200, never trained on).
# imitation+ppo, stage 2: PPO from the DAgger model of the same seed (stage 1,
# level1_translating_mixed_imitation_half.yaml, 2.5 M agent-steps), level1_translating over mixed sizes (16 swarms of 10, 8 of 20, 4 of 50, 2 of 100), for the other half
# of the 5 M budget. The cloned policy's std is set to 0.2 (log −1.6) so that exploration does not bury
# it; a smaller learning rate than from scratch. Raw observations, as the cloned policy learnt them.
scenario: level1_translating
algo: ppo
init_from: runs/scale/level1_translating_mixed_speed_imitation_half/seed{seed}/model.zip
init_log_std: -1.6
total_timesteps: 2500000            # + 2.5 M of stage 1: the N = 100 budget of every learned family
mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}   # 720 robots per step
env: {num_robots: 100, interface: {observe_speed: true}}
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
normalize: true
normalize_obs: false
policy_net: [64, 64]
hyperparams:
  n_steps: 32
  batch_size: 2304
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
