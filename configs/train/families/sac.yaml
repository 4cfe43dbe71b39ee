# SAC (SB3) over the flat observation, one policy shared by every robot: off-policy, every robot slot a
# transition per step. SB3's defaults but for the entropy target's start, the swarms and the window; its
# search is tuning's `sac` study.
algo: sac
normalize: true
policy_net: [256, 256]
train_env: {duration: 4.0}
hyperparams: {learning_rate: 0.0003, batch_size: 1024, buffer_size: 1000000, tau: 0.005, gamma: 0.98,
              gradient_steps: 4, learning_starts: 10000, ent_coef: auto_0.1}
sizes:
  10: {total_timesteps: 3000000, num_swarms: 8}
  100: {total_timesteps: 5000000, num_swarms: 2}
