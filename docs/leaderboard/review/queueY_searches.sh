#!/bin/bash
# Session 8: finish DAgger's search (31 of 40 complete), then resume GNN PPO's (9 of 40), each resumed from the
# committed study (docs/leaderboard/review/tuning/*.db copied into runs/tune/).
cd /work/clones/q1
date -u +"%H:%M:%S dagger"
bash docs/leaderboard/review/queueJ_imitation_search.sh
date -u +"%H:%M:%S gnn"
bash docs/leaderboard/review/queueK_gnn_search.sh
date -u +"%H:%M:%S done"
