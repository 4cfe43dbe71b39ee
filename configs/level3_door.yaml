# Learning level 3: the paper's door_circle for learners: level 2 with the door (scaled with the swarm).
extends: level2_scaling
name: level3_door
description: learning level 3, door_circle (10 robots, learner interface)
obstacle: {kind: door}
