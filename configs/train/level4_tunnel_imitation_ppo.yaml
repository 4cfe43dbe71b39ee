# imitation+ppo, stage 2: PPO from the DAgger model of the same seed (stage 1,
# level4_tunnel_imitation_half.yaml, 1.5 M agent-steps), level4_tunnel with its 10 robots, for the other half of
# the 3 M budget; the cloned policy's std set to 0.2 (log −1.6), a smaller learning rate than from scratch.
scenario: level4_tunnel
algo: ppo
init_from: runs/scale/level4_tunnel_imitation_half/seed{seed}/model.zip
init_log_std: -1.6
total_timesteps: 1500000            # + 1.5 M of stage 1: the N = 10 budget of every learned family
num_swarms: 32                     # 320 robots per step
train_env: {duration: 4.0, start_time: [0.0, 8.0]}
normalize: true
normalize_obs: false
policy_net: [64, 64]
hyperparams:
  n_steps: 32
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.98
  gae_lambda: 0.95
  ent_coef: 0.0
