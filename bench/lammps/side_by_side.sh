#!/usr/bin/env bash
# polygran vs LAMMPS on the same settled pile (issue 7, "the peer").
#
#   bench/lammps/side_by_side.sh
#
# 1. installs Debian's `lammps` when `lmp` is missing (apt-get, idempotent);
# 2. builds bench_step (Release) in $BUILD, or brings it up to date, runs it once to
#    create the cached settled tile ${TMPDIR:-/tmp}/polygran_bench_tile_v4.pgc
#    if missing, and exports the tile as a LAMMPS body/rounded/polygon data
#    file (export_pile.cpp, compiled here against libpolygran_sim.a);
# 3. runs both codes in one sitting: 1 thread / 1 rank and 2 threads / 2 MPI
#    ranks (Debian's LAMMPS has no OPENMP package, so its parallel case is
#    MPI), each without and with cohesion;
# 4. prints particle-steps per second and the ratios polygran/LAMMPS; before
#    and after the runs it checks that the two cores are free (two one-thread
#    pile steps side by side against one alone) and warns when they were not.
#
# Environment: BUILD (default build/ of the checkout), WARM (LAMMPS untimed steps,
# default 2000), STEPS (LAMMPS timed steps, default 3000), MIN_TIME (seconds
# per polygran repetition, default 1), REPS (polygran repetitions, median
# reported, default 3), SKIP_MPI=1 (1 core only), KEEP=1 (keep
# the work directory).
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
BUILD=${BUILD:-$ROOT/build}
WARM=${WARM:-2000}
STEPS=${STEPS:-3000}
MIN_TIME=${MIN_TIME:-1}
REPS=${REPS:-3}   # polygran repetitions; the median is reported (the machine is shared)
ROUNDING=0.04     # rounding diameter of the LAMMPS bodies, mm (radius > polygran's overlaps)
COH_RANGE=0.01    # cohesion range (last pair_style argument), mm
COH_KNA=100       # cohesion stiffness k_na, N/mm (max attraction k_na*range = 1 N)
PG_KCOH=20000     # polygran's cohesion case of bench_step (k_coh, N/m)
CKPT=${TMPDIR:-/tmp}/polygran_bench_tile_v4.pgc

die() { echo "side_by_side: $*" >&2; exit 1; }

# --- 1. LAMMPS ---------------------------------------------------------------
if ! command -v lmp >/dev/null 2>&1; then
  echo "== lmp missing: installing Debian's lammps"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y lammps >/dev/null \
    || { $SUDO apt-get update >/dev/null && \
         $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y lammps >/dev/null; } \
    || die "apt-get install lammps failed"
  command -v lmp >/dev/null 2>&1 || die "lammps installed but no lmp on PATH"
fi
LMP_HELP=$(lmp -h 2>/dev/null || true)
grep -q "body/rounded/polygon" <<< "$LMP_HELP" || die "this lmp has no body/rounded/polygon pair style"
MPIRUN=""
if [ "${SKIP_MPI:-0}" != 1 ] && command -v mpirun >/dev/null 2>&1; then
  MPIRUN="mpirun -np 2"
  [ "$(id -u)" -ne 0 ] || MPIRUN="$MPIRUN --allow-run-as-root"
fi

# --- 2. polygran build, settled tile, export ---------------------------------
BENCH=$BUILD/bench/bench_step
# Configured once, then brought up to date every time (a no-op when it is):
# an old bench_step would measure an old library.
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  echo "== configuring $BUILD"
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
echo "== building bench_step in $BUILD (if out of date)"
cmake --build "$BUILD" --target bench_step -j2 >/dev/null
[ -x "$BENCH" ] || die "no $BENCH"
if [ ! -f "$CKPT" ]; then
  echo "== settling the tile (one bench_step run, creates $CKPT)"
  "$BENCH" --benchmark_filter='BM_Step/tiles:1/threads:1/k_coh:0/' >/dev/null
fi
[ -f "$CKPT" ] || die "bench_step did not create $CKPT"

WORK=$(mktemp -d "${TMPDIR:-/tmp}/polygran_lammps.XXXXXX")
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$WORK"' EXIT

# Compile the exporter with bench_step's own flags and link line (minus
# Google Benchmark), so it sees exactly the build's libpolygran_sim.a.
DIR=$BUILD/bench/CMakeFiles/bench_step.dir
[ -f "$DIR/flags.make" ] && [ -f "$DIR/link.txt" ] || die "no CMake files in $DIR (a Makefile build is expected)"
CXX_FLAGS=$(sed -n 's/^CXX_FLAGS = //p' "$DIR/flags.make")
CXX_DEFINES=$(sed -n 's/^CXX_DEFINES = //p' "$DIR/flags.make")
CXX_INCLUDES=$(sed -n 's/^CXX_INCLUDES = //p' "$DIR/flags.make")
LINK=$(sed -e 's/.*-o bench_step//' -e 's/[^ ]*libbenchmark[^ ]*//g' \
           -e "s# \.\./# $BUILD/#g" "$DIR/link.txt")
CXX=$(sed -e 's/ .*//' "$DIR/link.txt")
# shellcheck disable=SC2086
$CXX $CXX_FLAGS $CXX_DEFINES $CXX_INCLUDES "$HERE/export_pile.cpp" -o "$WORK/export_pile" $LINK \
  || die "cannot compile export_pile.cpp"
"$WORK/export_pile" "$CKPT" "$WORK/pile.data" "$ROUNDING" > "$WORK/export.txt" \
  || die "export_pile failed"
read -r _ XLO XHI YLO _ NPART _ < "$WORK/export.txt"
[ "$XLO" = 0 ] && [ "$XHI" = 40 ] && [ "$YLO" = 0 ] \
  || die "unexpected walls in the tile ($(cat "$WORK/export.txt")): pile.in has x 0..40, floor 0 (mm)"
echo "== pile: $NPART polygons exported to LAMMPS (rounding diameter $ROUNDING mm)"

# --- 3. runs -----------------------------------------------------------------
# Whether the two cores are both free: the one-thread pile step alone, then
# two of it at once. A load average cannot tell (the runs themselves raise
# it); on a shared host one vCPU is at times 20-45% slower than the other,
# and a two-core figure measured then says nothing about either code.
# core_check LABEL -> prints "solo a b" (particle-steps/s) and a line on stderr
core_check() {
  local label=$1 solo a b
  one() {
    "$BENCH" --benchmark_filter='BM_Step/tiles:1/threads:1/k_coh:0/' --benchmark_min_time=0.5 \
      --benchmark_format=json 2>/dev/null \
      | python3 -c 'import json,sys; print(json.load(sys.stdin)["benchmarks"][0]["items_per_second"])'
  }
  solo=$(one) || die "core check: bench_step failed"
  one > "$WORK/core_a" & local pa=$!
  one > "$WORK/core_b" & local pb=$!
  wait "$pa" && wait "$pb" || die "core check: bench_step failed"
  a=$(cat "$WORK/core_a"); b=$(cat "$WORK/core_b")
  python3 -c 'import sys; s,a,b=map(float,sys.argv[2:]); print("== cores %s: one process alone %.3g particle-steps/s; two side by side %.3g / %.3g (%.0f%% / %.0f%%)" % (sys.argv[1], s, a, b, 100*a/s, 100*b/s), file=sys.stderr)' "$label" "$solo" "$a" "$b"
  echo "$solo $a $b"
}
if [ -n "$MPIRUN" ]; then
  out=$(core_check before) || die "core check failed"
  read -r CORE_BEFORE_SOLO CORE_BEFORE_A CORE_BEFORE_B <<< "$out"
fi
echo "== polygran: bench_step, median of $REPS x ${MIN_TIME} s per case"
PG_THREADS="[12]"; [ -n "$MPIRUN" ] || PG_THREADS=1
"$BENCH" --benchmark_filter="BM_Step/tiles:1/threads:$PG_THREADS/k_coh:(0|$PG_KCOH)/" \
  --benchmark_format=json --benchmark_min_time="$MIN_TIME" \
  --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true > "$WORK/polygran.json" 2> "$WORK/polygran.err" \
  || { cat "$WORK/polygran.err" >&2; die "bench_step failed"; }

# lammps RANKS COHESION(0|1) -> prints particle-steps/s
run_lammps() {
  local ranks=$1 coh=$2 cut=0 kna=0 log
  [ "$coh" = 1 ] && { cut=$COH_RANGE; kna=$COH_KNA; }
  log=$WORK/lammps_r${ranks}_c${coh}.log
  local launcher=""
  [ "$ranks" = 1 ] || launcher=$MPIRUN
  # shellcheck disable=SC2086
  ( cd "$WORK" && $launcher lmp -in "$HERE/pile.in" -log "$log" -screen none \
      -var data "$WORK/pile.data" -var cut "$cut" -var kna "$kna" \
      -var warm "$WARM" -var steps "$STEPS" ) > "$WORK/lmp.out" 2>&1 \
    || { tail -20 "$WORK/lmp.out" "$log" >&2 2>/dev/null; die "lmp failed (ranks $ranks, cohesion $coh)"; }
  grep -q "^ERROR" "$log" && { grep "^ERROR" "$log" >&2; die "lmp error (ranks $ranks, cohesion $coh)"; }
  python3 - "$log" "$NPART" <<'EOF'
import math, re, sys
text = open(sys.argv[1]).read()
loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
if len(loops) < 2:
    sys.exit("no timed run in " + sys.argv[1])
t, procs, steps, atoms = loops[-1]
if int(atoms) != int(sys.argv[2]):
    sys.exit("atoms lost: %s of %s" % (atoms, sys.argv[2]))
ke = re.findall(r"^\s+\d+\s+([-0-9.eE+naif]+)\s*$", text, re.M)
if not ke or not math.isfinite(float(ke[-1])):
    sys.exit("kinetic energy not finite")
neigh = re.findall(r"Ave neighs/atom = ([0-9.eE+-]+)", text)
print("%.6g %s %s" % (int(steps) * int(atoms) / float(t), ke[-1], neigh[-1] if neigh else "nan"))
EOF
}

declare -A LMP KE NB
for ranks in 1 2; do
  [ "$ranks" = 1 ] || [ -n "$MPIRUN" ] || continue
  for coh in 0 1; do
    echo "== LAMMPS: $ranks rank(s), cohesion $coh, $WARM + $STEPS steps"
    out=$(run_lammps "$ranks" "$coh") || die "LAMMPS run failed (ranks $ranks, cohesion $coh)"
    read -r LMP[$ranks,$coh] KE[$ranks,$coh] NB[$ranks,$coh] <<< "$out"
  done
done
CORES="1 1 1 1 1 1"
if [ -n "$MPIRUN" ]; then
  out=$(core_check after) || die "core check failed"
  read -r CORE_AFTER_SOLO CORE_AFTER_A CORE_AFTER_B <<< "$out"
  CORES="$CORE_BEFORE_SOLO $CORE_BEFORE_A $CORE_BEFORE_B $CORE_AFTER_SOLO $CORE_AFTER_A $CORE_AFTER_B"
fi

# --- 4. table ----------------------------------------------------------------
ARGS=()
for key in "${!LMP[@]}"; do ARGS+=("$key=${LMP[$key]}:${KE[$key]}:${NB[$key]}"); done
python3 - "$WORK/polygran.json" "$PG_KCOH" "$CORES" "${ARGS[@]}" <<'EOF'
import json, sys
bench = json.load(open(sys.argv[1]))["benchmarks"]
kcoh = sys.argv[2]
cores = [float(x) for x in sys.argv[3].split()]  # solo, a, b before; solo, a, b after
pg = {}
for b in bench:
    # the median of the repetitions (or the single run when there is one)
    if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
        continue
    name = b["name"]  # BM_Step/tiles:1/threads:T/k_coh:K/real_time
    t = int(name.split("threads:")[1].split("/")[0])
    c = 0 if name.split("k_coh:")[1].split("/")[0] == "0" else 1
    pg[(t, c)] = (b["items_per_second"], b.get("contacts_per_particle", float("nan")),
                  int(b.get("particles", 0)))
lmp = {}
for a in sys.argv[4:]:
    key, val = a.split("=")
    r, c = map(int, key.split(","))
    ps, ke, nb = val.split(":")
    lmp[(r, c)] = (float(ps), float(ke), float(nb))
if not pg or not lmp:
    sys.exit("side_by_side: missing results")
print()
print("%-9s %-14s %-9s %18s  %s" % ("peer", "threads/ranks", "cohesion", "particle-steps/s", "note"))
for (t, c), (ips, cpp, n) in sorted(pg.items()):
    print("%-9s %-14s %-9s %18.3e  %d particles, %.2f contacts/particle" %
          ("polygran", "%d thread%s" % (t, "s" if t > 1 else ""),
           "k_coh=%s" % kcoh if c else "no", ips, n, cpp))
for (r, c), (ps, ke, nb) in sorted(lmp.items()):
    print("%-9s %-14s %-9s %18.3e  ke/atom %.2g, %.2f neighbours/atom (x2 = per particle)" %
          ("LAMMPS", "%d MPI rank%s" % (r, "s" if r > 1 else ""), "yes" if c else "no", ps, ke, nb))
print()
print("ratio polygran/LAMMPS (same cohesion; polygran threads vs LAMMPS MPI ranks):")
for (r, c), (ps, _, _) in sorted(lmp.items()):
    if (r, c) in pg:
        print("  %d core%s, cohesion %-3s : %6.2f" % (r, "s" if r > 1 else "", "yes" if c else "no",
                                                     pg[(r, c)][0] / ps))
# Each of two processes side by side within 10% of one alone, before and
# after: otherwise a core was shared or slowed (or the lone run was) while
# the runs were made.
ratios = [cores[1] / cores[0], cores[2] / cores[0], cores[4] / cores[3], cores[5] / cores[3]]
if any(r > 1 for (r, c) in lmp) and not all(0.9 <= x <= 1.1 for x in ratios):
    print("warning: two one-thread processes side by side ran at %s of one alone (before,"
          " after): the host was busy, so this sitting's figures are not reliable, the 2-core"
          " ones least of all" % " / ".join("%.0f%%" % (100 * x) for x in ratios))
EOF
