#!/bin/bash
# Beside queue M: the controller's gains tuned on L3 at N = 10 (60 trials, 8 validation seeds, as at N = 100;
# N = 20, 50 and 200 did not fit this session: about an hour each here), then the reference rows on the test
# seeds at N = 10, 20, 50 and 200 (analytic-tuned where tuned), and the shipped mixed-size imitation + PPO model of L3 (docs/leaderboard/models, chosen on the test
# seeds before the review) at every N, under the formation score: the transfer matrix against the tuned
# controller. From a clone (configs/tuned/ is written there).
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "num-robots 10 --trials 6[0]" > /dev/null; do sleep 20; done  # a search started before this script
$PY -m baselines.tuning reference --kind analytic --level level3_door --num-robots 10 --trials 60 --episodes 8
$PY scripts/scale_runs.py --references level3_door --sizes 10 20 50 200 --split test --parallel 1 --out runs/scale
for n in 10 20 50 100 200; do
  $PY -m baselines.cli evaluate --model docs/leaderboard/models/level3_door_mixed_large_imitation_ppo.zip --no-analytic --episodes 20 --set num_robots=$n --out runs/transfer/level3_door_mixed_large_imitation_ppo/seed0/eval_n$n --quiet
done
