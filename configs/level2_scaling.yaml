# Learning level 2: level 1 with door_circle's scaling schedule (half size on [8, 10] s), no walls.
extends: level1_translating
name: level2_scaling
description: learning level 2, a translating circle that shrinks and grows back (10 robots, learner interface)
duration: 16.0
snapshots: [0.0, 4.0, 8.0, 10.0, 14.0, 16.0]
motion:
  s1: {knots: [[4.0, 1.0], [8.0, 0.5], [10.0, 0.5], [14.0, 1.0]]}
  s2: {knots: [[4.0, 1.0], [8.0, 0.5], [10.0, 0.5], [14.0, 1.0]]}
