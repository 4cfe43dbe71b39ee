#!/bin/bash
# Late fall, the crowding's externality: a pair's spacing terms are paid by both robots, so an independent
# learner sees half of what its crowding costs the swarm, and the region terms in full. ppo-anneal-full with
# the pairwise terms' weights doubled (w_spacing 0.5 -> 1, w_formation 1 -> 2, w_collision 0.4 -> 0.8), so that
# each robot's own gradient on them is the swarm's; L3 at N = 100, seed 0, 5 M agent-steps, a checkpoint
# every million scored on validation seeds 500-507.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set env.interface.reward.w_spacing=1.0 --set env.interface.reward.w_formation=2.0 \
  --set env.interface.reward.w_collision=0.8 --tag pair2
date -u +"%H:%M:%S done"
