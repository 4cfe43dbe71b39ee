# As level1_translating_mixed_imitation_half.yaml, with the learner's speed field (learner.observe_speed): the policy sees
# r / (10 v_max dt), how far its action carries at this swarm's size, so that one policy can scale its
# actions with N (the mixed-size student's actions ran 15 % large at N = 200, never trained on).
# Stage 1 of imitation+ppo (configs/train/level1_translating_mixed_imitation_ppo.yaml): DAgger for half the budget.
# Imitation of the analytic controller (DAgger), into PPO's MLP, one policy for every swarm size: level1_translating
# trained over mixed sizes (16 swarms of 10, 8 of 20, 4 of 50, 2 of 100 in one batch), evaluated at N = 10,
# 20, 50, 100 and 200.
scenario: level1_translating
algo: imitation                    # DAgger on the controller's velocity field (baselines.imitation)
normalize: false
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
total_timesteps: 2500000            # the first half of imitation+ppo's 5 M
mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}   # 720 robots per step
env: {num_robots: 100, interface: {observe_speed: true}}            # the size it is evaluated at unless num_robots is set
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
