#!/bin/bash
# Probe beside queue R: ppo-curriculum with the N = 10 PPO family's learning rate (3e-4 against ppo-tuned's
# 3.5e-5, whose small-N stages learnt little at their own size), seed 0; the 1 M checkpoint (the N = 10 stage)
# scored at N = 10 and the final model at N = 100, each on 8 validation seeds.
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
R=runs/curriculum_lr3e-4/seed0
$PY -m baselines.cli train --family ppo-curriculum --scenario level3_door --size 100 --seed 0 --set hyperparams.learning_rate=0.0003 --out $R --quiet
$PY -m baselines.cli evaluate --model $R/checkpoints/1000000/model.zip --no-analytic --split validation --episodes 8 --set num_robots=10 --out $R/eval_1M_n10_validation --quiet
$PY -m baselines.cli evaluate --model $R/model.zip --no-analytic --split validation --episodes 8 --out $R/eval_n100_validation --quiet
date -u +"%H:%M:%S done"
