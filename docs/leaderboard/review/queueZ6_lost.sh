#!/bin/bash
# Late fall, the lost penalty: each run's peak checkpoint loses robots (1-9 per 100) and its later ones lose
# none and crowd. The default lost penalty is the step bound over (1 - reward.gamma) = 4 / 0.01 = 400, set
# for a learner discounting at 0.99, twice what it needs at ppo-tuned's gamma 0.98 (200). ppo-anneal-full with
# env.interface.reward.gamma = 0.98 (penalty 200), L3 at N = 100, seed 0, 5 M agent-steps, every checkpoint
# scored on validation seeds 500-507.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set env.interface.reward.gamma=0.98 --tag lost200
date -u +"%H:%M:%S done"
