# Residual PPO on level3_door: the learned force (± residual_scale · 200 N) is added to the analytic
# controller's, at the controller's own 2 ms period (one 2 ms physics step per action). The learner
# sees its region-frame observation and bounded reward; the controller reads the paper's observation.
scenario: level3_door
algo: ppo
total_timesteps: 3000000
num_swarms: 32
env: {action: {kind: force}, physics_dt: 0.002, substeps: 1,
      interface: {reward: {gamma: 0.995}}}   # the discount below: the lost penalty is bound / (1 − γ)
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
residual: true
residual_scale: 0.05              # ± 10 N on top of the controller
normalize: true
policy_net: [64, 64]
hyperparams:
  n_steps: 64
  batch_size: 2048
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.995                    # 2 ms steps: a 0.4 s horizon
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: {log_std_init: -1.0}
