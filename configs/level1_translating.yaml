# Learning level 1: level 0 with the circle translating at the paper's 1 m/s (scaled with the swarm).
extends: level0_static
name: level1_translating
description: learning level 1, a translating circle (10 robots, learner interface)
motion:
  velocity: [1.0, 0.0]
