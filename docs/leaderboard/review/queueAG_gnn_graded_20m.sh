#!/bin/bash
# Which of ppo-gnn-graded's two changes holds its curve up past 5 M: ppo-gnn-tuned paid the graded crowding
# indicator (formation_spacings at the score's five spacings) at its constant learning rate, over 20 M, L3 at
# N = 100, training seed 0, checkpoints at 1, 2, 5, 10, 15 and 20 M scored on validation seeds 500-507. Its
# first 5 M repeat the 5 M probe's (queueZ21_gnn_graded.sh). The other change alone runs beside it
# (queueAG_gnn_lr0_20m.sh); both at nice 19, behind the record queue (queueAF).
# (nice alone did not hold them back: each setsid session is its own scheduler autogroup, so at 03:06 UTC
# their autogroups were set to nice 19 by `echo 19 > /proc/PID/autogroup`.) Stopped at 15 M when the session ended.
cd /work/clones/q3
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
nice -n 19 $PY scripts/curve_runs.py --family ppo-gnn-tuned --level level3_door --seeds 0 --agent-steps 20000000 \
  --at 1 2 5 10 15 20 --episodes 8 --out runs/curves \
  --set "env.interface.reward.formation_spacings=[0.8, 0.85, 0.9, 0.95, 1.0]" --tag graded-20m
date -u +"%H:%M:%S done"
