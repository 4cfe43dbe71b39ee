#!/bin/bash
# After queue S: every checkpoint of its run on PPO's own 2 s training windows, deterministic and with the
# model's own learned std (scripts/exploration_noise.py from /work/main, the same environment code), 8
# validation seeds; the deterministic full-episode curve is curve_runs' own.
export OMP_NUM_THREADS=1 MPLBACKEND=Agg PYTHONPATH=/work/main
PY=/work/main/.venv/bin/python
RUN=$PWD/runs/curves/level3_door_n100_ppo-tuned/seed0
while pgrep -f "curve_runs.py --family ppo-tuned" > /dev/null; do sleep 30; done
date -u +"%H:%M:%S probe"
cd /work/main && $PY scripts/exploration_noise.py $(ls -d $RUN/checkpoints/* | sort -V | sed 's#$#/model.zip#') \
  --std own --window 2 --episodes 8 --json $RUN/late_fall_windows.json
date -u +"%H:%M:%S done"
