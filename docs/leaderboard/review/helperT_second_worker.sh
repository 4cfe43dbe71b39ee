#!/bin/bash
# A second worker on queue T's study (queueT_tuned_n200.sh; queue R in the clone) (N = 200) until it holds 60 trials, then the searches that wait for a core:
# queue J (DAgger, clone q3) to its 40 trials, then queue P (imitation + PPO, then SAC; clone q5).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S second worker on N = 200"
$PY -m baselines.tuning reference --kind analytic --level level3_door --num-robots 200 --trials 60 --episodes 8
date -u +"%H:%M:%S queue J"
(cd ../q3 && ./queueJ_imitation_search.sh >> runs/queues/queueJ.log 2>&1)
date -u +"%H:%M:%S queue P"
(cd ../q5 && ./queueP_two_stage_and_sac.sh >> runs/queues/queueP.log 2>&1)
date -u +"%H:%M:%S done"
