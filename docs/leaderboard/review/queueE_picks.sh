#!/bin/bash
# After queues C (q2) and D (q3): every learned family's checkpoint picked on validation seeds, the pick on
# the test seeds (scripts/pick_checkpoint.py, from the main tree's code).
export OMP_NUM_THREADS=1 MPLBACKEND=Agg
cd /work/main
PY=/work/main/.venv/bin/python
while pgrep -f queueC_after_A.sh > /dev/null || pgrep -f queueD_ppo_tuned.sh > /dev/null; do sleep 60; done
$PY scripts/pick_checkpoint.py /work/clones/q3/runs/scale/level1_translating_n100_ppo-tuned /work/clones/q3/runs/scale/level4_tunnel_n100_ppo-tuned --episodes 8 --out /work/clones/q3/runs/picked
$PY scripts/pick_checkpoint.py "/work/clones/q2/runs/scale/level3_door_n100_imitation+ppo" /work/clones/q2/runs/scale/level3_door_n100_ppo --episodes 8 --out /work/clones/q3/runs/picked
$PY scripts/pick_checkpoint.py /work/clones/q3/runs/scale/level3_door_n100_ppo-tuned --episodes 8 --out /work/clones/q3/runs/picked
