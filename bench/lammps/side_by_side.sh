#!/usr/bin/env bash
# polygran vs LAMMPS on the same settled pile (issue 7, "the peer").
#
#   bench/lammps/side_by_side.sh
#
# 1. installs Debian's `lammps` when `lmp` is missing (apt-get, idempotent);
# 2. builds bench_step (Release) in $BUILD unless it is there, runs it once to
#    create the cached settled tile ${TMPDIR:-/tmp}/polygran_bench_tile_v2.pgc
#    if missing, and exports the tile as a LAMMPS body/rounded/polygon data
#    file (export_pile.cpp, compiled here against libpolygran_sim.a);
# 3. runs both codes in one sitting: 1 thread / 1 rank and 2 threads / 2 MPI
#    ranks (Debian's LAMMPS has no OPENMP package, so its parallel case is
#    MPI), each without and with cohesion;
# 4. prints particle-steps per second and the ratios polygran/LAMMPS.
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
CKPT=${TMPDIR:-/tmp}/polygran_bench_tile_v2.pgc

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
if [ ! -x "$BENCH" ]; then
  echo "== building bench_step in $BUILD"
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" --target bench_step -j2 >/dev/null
fi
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
echo "== load before: $(uptime)"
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
echo "== load after: $(uptime)"
LOAD1=$(cut -d' ' -f1 /proc/loadavg)
NCPU=$(nproc)

# --- 4. table ----------------------------------------------------------------
ARGS=()
for key in "${!LMP[@]}"; do ARGS+=("$key=${LMP[$key]}:${KE[$key]}:${NB[$key]}"); done
python3 - "$WORK/polygran.json" "$PG_KCOH" "$LOAD1" "$NCPU" "${ARGS[@]}" <<'EOF'
import json, sys
bench = json.load(open(sys.argv[1]))["benchmarks"]
kcoh = sys.argv[2]
load1, ncpu = float(sys.argv[3]), int(sys.argv[4])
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
for a in sys.argv[5:]:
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
if load1 > ncpu - 1:
    print("warning: load average %.2f on %d cores at the end: the 2-core figures share the"
          " machine with other work and are not reliable (1-core figures less affected)"
          % (load1, ncpu))
EOF
