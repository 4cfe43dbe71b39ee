#!/bin/bash
# Re-evaluation at N = 200 after the control period shrinks above 100 robots (control_reference_robots).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_imitation_ppo level3_door_ppo --seeds 0 1 2 3 4 --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_ppo level3_door_mixed_set level3_door_mixed_set_imitation_ppo --seeds 0 --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --references level3_door level1_translating --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_imitation_ppo level1_translating_mixed_imitation_ppo --seeds 0 1 2 3 4 --sizes 200
