#!/usr/bin/env bash
# Reduced reproduction of the paper's Section IV: its 17 settings (3 targets at dpsi 0.20..0.65 by
# 0.05, then 1..8 targets at 0.25), LRTA* and NILRTA*, a 60 s limit per run, with as many
# scenarios per setting as a wall-clock budget allows (scenario index outermost, so an interrupted
# sweep leaves every setting equally far; the report keeps only scenarios finished everywhere).
#
# Usage: benchmarks/paper_series.sh [BUDGET_S_PER_HEURISTIC] [WORKERS] [OUT_ROOT]
# Example (what benchmarks/results/ holds): benchmarks/paper_series.sh 780 1 benchmarks/results
set -uo pipefail
budget=${1:-900}
workers=${2:-1}
root=${3:-benchmarks/results}
for heuristic in mhp-reach paper; do
    out="$root/paper_$heuristic"
    resume=()
    [ -s "$out/results.csv" ] && resume=(--resume)
    # SIGINT at the end of the budget: finished runs are on disk, the sweep stops cleanly (exit 124).
    timeout -s INT "$budget" lrta-mav bench --scenarios 2000 --seed 1 --time-limit 60 \
        --heuristic "$heuristic" --workers "$workers" --out "$out" --progress-interval 60 "${resume[@]}"
    rc=$?
    if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ]; then
        echo "bench exited with $rc" >&2
        exit "$rc"
    fi
    lrta-mav bench --out "$out" --report-only --complete-only
done
