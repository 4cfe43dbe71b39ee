# As level1_translating_mixed_imitation_half.yaml with sizes up to 150 (8 swarms of 10, 4 of 20, 4 of 50, 2 of 100, 2 of
# 150: 860 robots per step): N = 200 is still never trained on, but is a shorter step beyond the
# largest size trained on (an experiment on the transfer to N = 200).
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
mixed_sizes: {10: 8, 20: 4, 50: 4, 100: 2, 150: 2}   # 860 robots per step
env: {num_robots: 100}            # the size it is evaluated at unless num_robots is set
train_env: {duration: 4.0, start_time: [0.0, 4.0]}
