#!/bin/bash
# Late fall, the optimiser on the board's PPO: ppo-tuned (learnt std, 2 s windows) with Adam's betas (0.99, 0.99)
# at training seeds 1 and 2 to 5 M (seed 0 to 10 M is queueZ5's last run), L3 at N = 100, every checkpoint on
# validation seeds 500-507 (ppo-tuned's own 3-seed curve: review/curves/).
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-tuned --level level3_door --seeds 1 2 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves --set "hyperparams.policy_kwargs.optimizer_kwargs.betas=[0.99, 0.99]" --tag adam99
date -u +"%H:%M:%S done"
