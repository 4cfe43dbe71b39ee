#!/bin/bash
# lane B: references, the ceiling, mixed sizes and the N = 10 transfer rows
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --references level3_door --sizes 100
$PY -m baselines.ceiling --levels level1_translating level3_door level4_tunnel --sizes 10 20 50 100 200 --workers 1 --out runs/scale/ceiling.json
R --configs level3_door_mixed_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
R --references level4_tunnel level1_translating --sizes 100
R --configs level1_translating_mixed_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
R --references level3_door level1_translating --sizes 10 20 50 200
R --configs level3_door_ppo level3_door_imitation_ppo --seeds 0 --sizes 10 20 50 100 200
R --references level4_tunnel --sizes 10
R --configs level1_translating_ppo level1_translating_imitation_ppo level4_tunnel_ppo level4_tunnel_imitation_ppo --seeds 0 --sizes 10
R --configs level3_door_mixed_imitation_ppo level1_translating_mixed_imitation_ppo --seeds 1 --sizes 10 20 50 100 200
R --configs level3_door_ppo level3_door_imitation_ppo --seeds 1 2 --sizes 10 20 50 100 200
R --configs level3_door_mixed_imitation_ppo level1_translating_mixed_imitation_ppo --seeds 2 --sizes 10 20 50 100 200
echo QUEUE B DONE
