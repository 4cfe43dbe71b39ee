#!/bin/bash
# After the restart: the rest of queue C in /work/clones/q2 at main's code, PPO at its family file's
# settings (untuned) on L3 at N = 100, five seeds, then its picks on validation seeds.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
rm -rf runs/scale/level3_door_n100_ppo/seed0  # killed mid-run, without a model
$PY scripts/scale_runs.py --families ppo:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
$PY scripts/pick_checkpoint.py runs/scale/level3_door_n100_ppo --episodes 8 --out runs/picked
