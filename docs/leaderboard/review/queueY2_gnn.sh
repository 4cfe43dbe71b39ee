#!/bin/bash
# Session 8: GNN PPO's search resumed (9 of 40 complete at the start), from the committed study copied into
# runs/tune/. It is stopped at the session's end and resumes in a later one.
cd /work/clones/q1
date -u +"%H:%M:%S gnn"
bash docs/leaderboard/review/queueK_gnn_search.sh
date -u +"%H:%M:%S done"
