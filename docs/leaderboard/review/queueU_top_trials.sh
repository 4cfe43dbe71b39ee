#!/bin/bash
# PPO's search, second rung: its best 4 trials (by the 2 M validation score) at the record runs' 5 M, training
# seed 0, every checkpoint on validation seeds 500-507; trial 23 (ppo-tuned) is left out, its 10 M run is
# queue S's. After queue S's probe, so that two jobs share the two cores.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "queueS2_probe.sh" > /dev/null; do sleep 30; done
date -u +"%H:%M:%S top trials"
$PY scripts/top_trials.py runs/ppo_level3_door_n100_2000k.db --family ppo --level level3_door --top 4 --skip 23 \
  --agent-steps 5000000 --episodes 8 --out runs/top_trials
date -u +"%H:%M:%S done"
