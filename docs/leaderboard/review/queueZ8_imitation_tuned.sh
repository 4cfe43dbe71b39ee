#!/bin/bash
# DAgger after its search: imitation-tuned (trial 21's configuration) at the full 5 M agent-steps, 5 training
# seeds, L3 at N = 100: validation rows and test rows for the
# board. Waits for the search to finish its 40 trials, and stops if trial 21 is no longer the best.
cd /work/clones/q5
export PYTHONPATH=$PWD OMP_NUM_THREADS=1 MPLBACKEND=Agg
PY=/work/main/.venv/bin/python
git log --oneline -1
while pgrep -f "baselines.tuning learner --family imitation " > /dev/null; do sleep 20; done
$PY - <<'PYEOF' || exit 1
import optuna
optuna.logging.set_verbosity(optuna.logging.WARNING)
s = optuna.load_study(study_name="imitation_level3_door_n100_2000k",
                      storage="sqlite:////work/clones/q1/runs/tune/imitation_level3_door_n100_2000k.db")
done = [t for t in s.trials if t.state.name == "COMPLETE"]
best = max(done, key=lambda t: t.value)
print(f"{len(done)} trials complete, best trial {best.number} at {best.value:.4f}")
raise SystemExit(0 if best.number == 21 else 1)
PYEOF
date -u +"%H:%M:%S validation"
$PY scripts/scale_runs.py --families imitation-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split validation --parallel 1 --out runs/scale
date -u +"%H:%M:%S test"
$PY scripts/scale_runs.py --families imitation-tuned:level3_door:100 --seeds 0 1 2 3 4 --sizes 100 --split test --parallel 1 --out runs/scale
date -u +"%H:%M:%S done"
