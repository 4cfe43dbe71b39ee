#!/bin/bash
# Late fall, the optimiser: ppo-anneal-full with Adam's betas (0.99, 0.99) instead of (0.9, 0.999) (Dohare et
# al. 2023, "Overcoming policy collapse in deep RL": PPO's returns collapse over long training and equal betas
# prevent it), L3 at N = 100, seed 0, 5 M agent-steps, a checkpoint every million scored on validation seeds
# 500-507. Starts after queueZ3_share.sh.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueZ3_share.sh" > /dev/null; do sleep 10; done
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "hyperparams.policy_kwargs.optimizer_kwargs.betas=[0.99, 0.99]" --tag adam99
date -u +"%H:%M:%S done"
