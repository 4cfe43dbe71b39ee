#!/bin/bash
# PPO after its search: 5 training seeds at the full budget on L3 at N = 100 (validation rows for the pick,
# test rows for the board), then its learning curve to 20 M (seed 0), then the same 5 seeds on L1 and L4.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
$PY scripts/scale_runs.py --families ppo-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split validation --parallel 1 --out runs/scale
$PY scripts/scale_runs.py --families ppo-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
$PY scripts/curve_runs.py --family ppo-tuned --level level3_door --seeds 0 --agent-steps 20000000 --at 1 2 5 10 20 --episodes 8 --out runs/curves
$PY scripts/scale_runs.py --families ppo-tuned:level1_translating:100 ppo-tuned:level4_tunnel:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
