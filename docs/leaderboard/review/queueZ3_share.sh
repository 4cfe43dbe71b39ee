#!/bin/bash
# Late fall, the credit: ppo-anneal-full paid a shared reward, each robot (1 - b) its own plus b its sensed
# neighbours' mean (interface.reward.neighbor_share = b): a robot crowding a neighbour pays the neighbour's cost
# too. b = 0.5 then 0.8, L3 at N = 100, seed 0, 5 M agent-steps, a checkpoint every million scored on validation
# seeds 500-507 (the score does not depend on the reward). Starts after queueZ2_freeze.sh.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueZ2_freeze.sh" > /dev/null; do sleep 10; done
for b in 0.5 0.8; do
  date -u +"%H:%M:%S train share $b"
  $PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 \
    --at 1 2 3 4 5 --episodes 8 --out runs/curves --set env.interface.reward.neighbor_share=$b --tag share${b#0.}
done
date -u +"%H:%M:%S done"
