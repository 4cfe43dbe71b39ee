# As level3_door_mixed_imitation_ppo.yaml with more of the batch at the large sizes (8 swarms of 10, 4 of 20,
# 4 of 50, 4 of 100: 400 of 760 robots at N = 100, against 200 of 720), to see whether the transfer to
# N = 200 (never trained on) follows the share of large swarms.
# imitation+ppo, stage 2: PPO from the DAgger model of the same seed (stage 1,
# level3_door_mixed_imitation_half.yaml, 2.5 M agent-steps), level3_door over mixed sizes (16 swarms of 10, 8 of 20, 4 of 50, 2 of 100), for the other half
# of the 5 M budget. The cloned policy's std is set to 0.2 (log −1.6) so that exploration does not bury
# it; a smaller learning rate than from scratch. Raw observations, as the cloned policy learnt them.
scenario: level3_door
algo: ppo
init_from: runs/scale/level3_door_mixed_large_imitation_half/seed{seed}/model.zip
init_log_std: -1.6
total_timesteps: 2500000            # + 2.5 M of stage 1: the N = 100 budget of every learned family
mixed_sizes: {10: 8, 20: 4, 50: 4, 100: 4}    # 760 robots per step
env: {num_robots: 100}
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
normalize: true
normalize_obs: false
policy_net: [64, 64]
hyperparams:
  n_steps: 32
  batch_size: 2432
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
