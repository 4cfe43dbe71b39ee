#!/bin/bash
# Late fall, the optimiser, longer: ppo-anneal-full with Adam's betas (0.99, 0.99) trained to 10 M (its std
# schedule 0.82 -> 0.1 then spans the 10 M), seeds 0 and 1, L3 at N = 100, every checkpoint on validation
# seeds 500-507. Starts after queueZ7_tuned_adam.sh.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueZ7_tuned_adam.sh" > /dev/null; do sleep 10; done
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal-full --level level3_door --seeds 0 1 --agent-steps 10000000 \
  --at 1 2 3 4 5 6 7 8 9 10 --episodes 8 --out runs/curves --set "hyperparams.policy_kwargs.optimizer_kwargs.betas=[0.99, 0.99]" --tag adam99-10m
date -u +"%H:%M:%S done"
