#!/bin/bash
# Late fall, the optimiser, more seeds: ppo-anneal-full with Adam's betas (0.99, 0.99) at training seeds 1 and 2,
# the same family with Adam's defaults at seeds 1 and 2 beside it, then ppo-tuned (the board's PPO: learnt std,
# 2 s windows) with betas (0.99, 0.99) at seed 0 to 10 M (its default-Adam run: review/late_fall/ppo-tuned_seed0/).
# L3 at N = 100, every checkpoint scored on validation seeds 500-507.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
B="hyperparams.policy_kwargs.optimizer_kwargs.betas=[0.99, 0.99]"
date -u +"%H:%M:%S anneal-full adam99"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 1 2 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "$B" --tag adam99
date -u +"%H:%M:%S anneal-full"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 1 2 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves
date -u +"%H:%M:%S ppo-tuned adam99"
$PY scripts/curve_runs.py --family ppo-tuned --level level3_door --seeds 0 --agent-steps 10000000 --at 1 2 3 4 5 6 8 10 \
  --episodes 8 --out runs/curves --set "$B" --tag adam99
date -u +"%H:%M:%S done"
