# Stage 1 of set imitation+ppo (level3_door_mixed_set_imitation_ppo.yaml): DAgger for half the budget, into
# the permutation-invariant policy (Deep Sets over the neighbour slots, then the MLP), one policy for every
# swarm size: level3_door over mixed sizes (16 swarms of 10, 8 of 20, 4 of 50, 2 of 100 in one batch),
# evaluated at N = 10, 20, 50, 100 and 200.
scenario: level3_door
algo: imitation                    # DAgger on the controller's velocity field (baselines.imitation)
normalize: false
extractor: neighbor_set            # Deep Sets over the neighbour slots (baselines.extractors)
extractor_kwargs: {hidden: 32, layers: 2}
policy_net: [64, 64]
imitation: {rounds: 10, beta: 0.5, epochs: 2, batch_size: 2048, learning_rate: 0.001, max_updates: 4000}
total_timesteps: 2500000            # the first half of imitation+ppo's 5 M
mixed_sizes: {10: 16, 20: 8, 50: 4, 100: 2}   # 720 robots per step
env: {num_robots: 100}            # the size it is evaluated at unless num_robots is set
train_env: {duration: 4.0, start_time: [0.0, 12.0]}
