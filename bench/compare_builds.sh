#!/usr/bin/env bash
# Two builds of polygran on the same benchmarks, in one sitting (the machine
# is shared, so only figures measured side by side compare):
#
#   bench/compare_builds.sh BUILD_A BUILD_B [FILTER]
#
# e.g. main's build against a build of a change, or against other compiler
# flags (docs/performance.md, Profile feedback). Runs BUILD_A's and BUILD_B's bench_step alternately, ROUNDS
# rounds (default 3) of REPS repetitions (default 3) of MIN_TIME seconds
# (default 1) each; prints each build's median particle-steps per second
# over all its repetitions, and B / A. FILTER: a --benchmark_filter (default
# the settled piles of 2k and 32k particles, 1 and 2 threads, dry, and 2k
# with cohesion; any BM_ benchmark of bench_step, e.g. BM_Checkpoint with
# POLYGRAN_BENCH_CHECKPOINT set).
set -euo pipefail

[ $# -ge 2 ] || { echo "usage: $0 BUILD_A BUILD_B [FILTER]" >&2; exit 2; }
A=$1
B=$2
FILTER=${3:-'BM_Step/tiles:(1|16)/threads:(1|2)/k_coh:0/|BM_Step/tiles:1/threads:1/k_coh:20000/'}
ROUNDS=${ROUNDS:-3}
REPS=${REPS:-3}
MIN_TIME=${MIN_TIME:-1}
for b in "$A" "$B"; do
  [ -x "$b/bench/bench_step" ] || { echo "compare_builds: $b/bench/bench_step is missing; build $b first" >&2; exit 2; }
done

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for round in $(seq "$ROUNDS"); do
  for side in A B; do
    dir=$A
    [ "$side" = B ] && dir=$B
    echo "round $round/$ROUNDS, $side ($dir), $(date +%H:%M:%S)" >&2
    # One line per repetition: name and particle-steps per second.
    "$dir/bench/bench_step" --benchmark_filter="$FILTER" --benchmark_min_time="$MIN_TIME" \
      --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=false --benchmark_format=csv 2>/dev/null |
      awk -F, '$1 == "name" { for (k = 1; k <= NF; ++k) if ($k == "items_per_second") col = k }
               /^"BM_/ && $1 !~ /_(mean|median|stddev|cv)"$/ {
                 name = $1; gsub(/"/, "", name); sub(/\/real_time$/, "", name)
                 print name, $col }' >> "$out/$side"
  done
done

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1]) }'; }
printf '%-42s %14s %14s %8s\n' benchmark "A (M/s)" "B (M/s)" "B / A"
for name in $(cut -d' ' -f1 "$out/A" | awk '!seen[$0]++'); do
  a=$(awk -v n="$name" '$1 == n { print $2 }' "$out/A" | median)
  b=$(awk -v n="$name" '$1 == n { print $2 }' "$out/B" | median)
  awk -v n="$name" -v a="$a" -v b="$b" 'BEGIN { printf "%-42s %14.3f %14.3f %8.3f\n", n, a / 1e6, b / 1e6, b / a }'
done
