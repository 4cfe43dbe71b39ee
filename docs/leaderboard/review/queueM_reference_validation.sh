#!/bin/bash
# After queue L: the reference rows (analytic, analytic-tuned, the velocity field, zero, random) on 20
# validation seeds (500-519) at N = 100 on L1, L3, L4, beside the learned families' validation rows: what a
# choice of the score's thresholds is decided on (docs/benchmark.md).
export OMP_NUM_THREADS=1 MPLBACKEND=Agg
cd /work/main
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueL_bounded_pick[s]" > /dev/null; do sleep 30; done
$PY scripts/scale_runs.py --references level3_door level1_translating level4_tunnel --sizes 100 --split validation --parallel 1 --out /work/clones/q3/runs/scale
