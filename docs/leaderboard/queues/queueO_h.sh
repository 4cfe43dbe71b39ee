#!/bin/bash
# Re-evaluation at N = 200 after the control period shrinks above 100 robots (control_reference_robots):
# the models are kept; only eval_n200 is redone (the 20 ms ones moved to eval_n200_20ms).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_large_imitation_ppo level1_translating_mixed_large_imitation_ppo --seeds 0 1 2 3 4 --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_150_imitation_ppo level1_translating_mixed_150_imitation_ppo --seeds 0 1 2 3 4 --sizes 200
$PY scripts/scale_runs.py --parallel 1 --out runs/scale --configs level3_door_mixed_speed_imitation_ppo --seeds 0 --sizes 200
