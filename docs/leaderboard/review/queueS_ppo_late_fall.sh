#!/bin/bash
# Why PPO's validation score falls after 3 M: ppo-tuned on L3 at N = 100, seed 0, to 10 M agent-steps with a
# checkpoint every million (the 20 M curve's configuration), its checkpoints then probed by
# scripts/late_fall.py (deterministic and sampled, training windows and full episodes, reward and score).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-tuned --level level3_door --seeds 0 --agent-steps 10000000 --at 1 3 5 10 \
  --episodes 8 --out runs/curves
date -u +"%H:%M:%S done"
