#!/usr/bin/env bash
# Reduced reproduction of the paper's Section IV on a small machine: its two series, unchanged
# (3 targets at dpsi 0.20..0.65 by 0.05; 1..8 targets at 0.25), LRTA* and NILRTA*, a 60 s limit per
# run, for the planner's admissible heuristic and for the paper's own, with as many scenarios per
# setting as a wall-clock budget allows. Each series is its own sweep (the target series is far
# slower: LRTA* at 7-8 targets often runs into the 60 s limit). Scenario index is the outer loop,
# so an interrupted sweep leaves every setting equally far; the report keeps only the scenarios
# finished for every setting and algorithm.
#
# Usage: benchmarks/paper_series.sh STEPS_BUDGET_S TARGETS_BUDGET_S [WORKERS] [OUT_ROOT] [HEURISTICS...]
# What benchmarks/results/ holds: see benchmarks/results/README.md for the exact invocation.
set -uo pipefail
steps_budget=${1:-600}
targets_budget=${2:-600}
workers=${3:-1}
root=${4:-benchmarks/results}
shift $(( $# < 4 ? $# : 4 ))
heuristics=("$@")
[ ${#heuristics[@]} -eq 0 ] && heuristics=(mhp-reach paper)

sweep() {  # sweep OUT BUDGET SERIES-OPTIONS...
    local out=$1 budget=$2
    shift 2
    local resume=()
    [ -s "$out/results.csv" ] && resume=(--resume)
    # SIGINT at the end of the budget: finished runs are on disk, the sweep stops cleanly (exit 124).
    timeout -s INT "$budget" lrta-mav bench --scenarios 2000 --seed 1 --time-limit 60 "$@" \
        --workers "$workers" --out "$out" --progress-interval 60 "${resume[@]}"
    local rc=$?
    if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ]; then
        echo "bench exited with $rc" >&2
        exit "$rc"
    fi
    lrta-mav bench --out "$out" --report-only --complete-only
}

for h in "${heuristics[@]}"; do
    sweep "$root/paper_${h}_steps" "$steps_budget" --heuristic "$h" --targets 3 \
        --steps 0.2,0.25,0.3,0.35,0.4,0.45,0.5,0.55,0.6,0.65
    sweep "$root/paper_${h}_targets" "$targets_budget" --heuristic "$h" --targets 1,2,3,4,5,6,7,8 --steps 0.25
done
