#!/bin/bash
# ppo-gnn-graded at a 10 ms control period (substeps 10 over the level's 1 ms physics; the level's is 20 ms):
# the one handicap the controller's rows lack (analytic-tuned acts every 2 ms). Discount and GAE lambda keep
# their time constants (0.98 -> 0.99, 0.9 -> 0.95 per step: sqrt per halved step); everything else is the
# family's. 20 M agent-steps (half the simulated time of a 20 ms run), L3 at N = 100, training seed 0,
# checkpoints at 1, 2, 5, 10, 15 and 20 M scored on validation seeds 500-507 at 10 ms.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-gnn-graded --level level3_door --seeds 0 --agent-steps 20000000 \
  --at 1 2 5 10 15 20 --episodes 8 --out runs/curves --set "env.substeps=10" \
  --set "hyperparams.gamma=0.99" --set "hyperparams.gae_lambda=0.95" --tag 10ms
date -u +"%H:%M:%S done"
