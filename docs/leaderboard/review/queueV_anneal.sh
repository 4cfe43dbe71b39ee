#!/bin/bash
# ppo-anneal (ppo-tuned with its std set 0.82 -> 0.1 over the run) on L3 at N = 100, seed 0, 5 M agent-steps with a
# checkpoint every million, each scored on validation seeds 500-507 (full episodes), then on the training's
# 2 s windows, deterministic and with the std it trained at (scripts/exploration_noise.py --std own).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
$PY scripts/curve_runs.py --family ppo-anneal --level level3_door --seeds 0 --agent-steps 5000000 --at 1 2 3 4 5 \
  --episodes 8 --out runs/curves
RUN=runs/curves/level3_door_n100_ppo-anneal/seed0
date -u +"%H:%M:%S probe"
$PY scripts/exploration_noise.py $(ls -d $RUN/checkpoints/* | sort -V | sed 's#$#/model.zip#') \
  --std own --window 2 --episodes 8 --json $RUN/late_fall_windows.json
date -u +"%H:%M:%S done"
