#!/bin/bash
# GNN PPO with its learning rate annealed: ppo-gnn-tuned (the GNN search's best, trial 45) with lr_schedule
# {final: 0} (linear to 0 over the run, as ppo-anneal-lr), L3 at N = 100, training seed 0, 5 M agent-steps,
# a checkpoint every million scored on validation seeds 500-507. Does the schedule keep the graph policy at
# its peak, as it kept the MLP's (docs/results/late_fall.md, reading 10)?
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-gnn-tuned --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "lr_schedule={final: 0.0}" --tag lr0
date -u +"%H:%M:%S done"
