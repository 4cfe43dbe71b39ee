# Learning level 0: gather 10 robots into a static circle and hold them there (no walls). The learner's interface:
# region-frame observations, a bounded reward, commanded velocities relative to the region's flow,
# a 20 ms control period over 1 ms physics. The circle is the paper's, scaled to 10 robots at the
# paper's density (radius 1.5·√(10/100) m); set num_robots to 20 or 100 for the larger swarms, which
# keeps the task in the region's units (the learner's speeds scale too: learner_reference_robots).
name: level0_static
kind: level                      # a learning level (the others extend this one)
description: learning level 0, a static circle (10 robots, learner interface)
num_robots: 10
scale_geometry: true
# The learner's speed bound (1 m/s, 3.16 × the region's speed at 10 robots), velocity scale, lost
# distance and reward length are given for 10 robots and scale with the geometry for other N.
learner_reference_robots: 10
# Above 100 robots the control period shrinks by √(100/N) (20 ms → 14 ms at N = 200): the speed bound
# grows with √N, the spacing r does not, and a policy reading its neighbours at a fixed period must
# not reach further per step than at the paper's size. N ≤ 100 keeps the 20 ms period.
control_reference_robots: 100
interface: learner
action: {kind: flow_velocity, v_max: 1.0}
physics_dt: 0.001
substeps: 20                     # 20 ms control period
duration: 8.0
snapshots: [0.0, 2.0, 4.0, 8.0]
start: {kind: scatter, enlarge: 1.5, velocity: flow}   # about 56 % start outside: gather, then hold
motion:
  velocity: [0.0, 0.0]
  s1: {knots: [[0.0, 1.0]]}
  s2: {knots: [[0.0, 1.0]]}
obstacle: {kind: none}
