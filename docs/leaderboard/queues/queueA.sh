#!/bin/bash
# lane A: the N = 100 headline runs (training at N = 100, evaluated at N = 100)
cd /work/trainG
export PYTHONPATH=/work/trainG OMP_NUM_THREADS=1
PY=/work/main/.venv/bin/python
R() { $PY scripts/scale_runs.py --parallel 1 --out runs/scale "$@"; }
R --configs level3_door_n100_imitation_ppo --seeds 0 1
R --configs level4_tunnel_n100_imitation_ppo --seeds 0 1
R --configs level3_door_n100_ppo --seeds 0
R --configs level3_door_n100_imitation_ppo level4_tunnel_n100_imitation_ppo --seeds 2
R --configs level1_translating_n100_imitation_ppo --seeds 0 1
R --configs level3_door_n100_set --seeds 0
R --configs level3_door_n100_imitation_ppo level4_tunnel_n100_imitation_ppo --seeds 3 4
R --configs level4_tunnel_n100_ppo level1_translating_n100_ppo --seeds 0
R --configs level1_translating_n100_imitation_ppo --seeds 2 3 4
R --configs level3_door_n100_ppo --seeds 1 2
echo QUEUE A DONE
