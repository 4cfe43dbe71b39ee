#!/bin/bash
# A second worker beside queue Q (same studies, same SQLite files; the searches stop at 60 trials across
# processes since a94da84): N = 20 until the study holds 60, then end queue Q's first worker on it (whose
# code predates the shared count) so that Q goes on to N = 50, and join that search too. Queue J (the
# DAgger search) is paused meanwhile so that two processes run on the two cores, and resumed at the end.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
date -u +"%H:%M:%S second worker on N = 20"
$PY -m baselines.tuning reference --kind analytic --level level3_door --num-robots 20 --trials 60 --episodes 8
kill 20778
sleep 60
date -u +"%H:%M:%S second worker on N = 50"
$PY -m baselines.tuning reference --kind analytic --level level3_door --num-robots 50 --trials 60 --episodes 8
kill -CONT -- -20771
date -u +"%H:%M:%S done"
