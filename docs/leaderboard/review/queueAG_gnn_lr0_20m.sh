#!/bin/bash
# Which of ppo-gnn-graded's two changes holds its curve up past 5 M: ppo-gnn-tuned with its learning rate
# annealed to 0 over 20 M and the level's own (0.90) crowding indicator, L3 at N = 100, training seed 0,
# checkpoints at 1, 2, 5, 10, 15 and 20 M scored on validation seeds 500-507. The other change alone, the
# graded indicator at the constant rate, runs beside it (queueAG_gnn_graded_20m.sh). Both run at nice 19,
# behind the record queue (queueAF), and take the cores when it ends.
# (nice alone did not hold them back: each setsid session is its own scheduler autogroup, so at 03:06 UTC
# their autogroups were set to nice 19 by `echo 19 > /proc/PID/autogroup`.) Stopped at 15 M when the session ended.
cd /work/clones/q4
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S train"
nice -n 19 $PY scripts/curve_runs.py --family ppo-gnn-tuned --level level3_door --seeds 0 --agent-steps 20000000 \
  --at 1 2 5 10 15 20 --episodes 8 --out runs/curves --set "lr_schedule={final: 0.0}" --tag lr0-20m
date -u +"%H:%M:%S done"
