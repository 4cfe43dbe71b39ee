#!/bin/bash
# After the machine's restart killed queues C-E (2026-12-22): the rest of queue D in /work/clones/q3 (L1's
# fifth ppo-tuned seed, L4's five), then the picks of every ppo-tuned run on validation seeds.
# Run from /work/clones/q3 at main's code; scale_runs keeps every finished run.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
$PY scripts/scale_runs.py --families ppo-tuned:level1_translating:100 ppo-tuned:level4_tunnel:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
for run in level3_door_n100_ppo-tuned level1_translating_n100_ppo-tuned level4_tunnel_n100_ppo-tuned; do
  $PY scripts/pick_checkpoint.py runs/scale/$run --episodes 8 --out runs/picked
done
