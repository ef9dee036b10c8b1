#!/usr/bin/env bash
# The explicit solve on MPI ranks against one process with threads (a build with
# PLCBC_WITH_MPI; docs/mpqp.md, "Running under MPI"): 1 rank x T threads, then K ranks x 1
# thread for each K given, all with the combinatorial explorer. Prints per run: the whole
# command's wall time and the solver's, the regions and sets_hash (equal across runs: the same
# region set), each rank's peak RSS and regions, the bytes exchanged (total, and active sets
# per level, all ranks together) and the candidates of each level (the work between exchanges).
# Usage: bash bench/mpi_solve.sh [BUILD_DIR] [CONFIG] [THREADS] [K...]
#   (defaults: build configs/quadcopter_n3.yaml 2 2)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
CONFIG=${2:-configs/quadcopter_n3.yaml}
THREADS=${3:-2}
shift $(( $# < 3 ? $# : 3 ))
RANKS=("$@")
[ ${#RANKS[@]} -gt 0 ] || RANKS=(2)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1}
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
SOLVE=(solve "$CONFIG" -o "$WORK/law.bin" --json --algorithm combinatorial --allow-incomplete
       --time-limit 20000)

# One line of figures from the run's JSON ($1), its wall time ($2) and its peak kB ($3).
report() {
  python3 - "$1" "$2" "$3" "$4" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
label, wall, peak_kb = sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
rss = j.get("peak_rss_mb_per_rank", [peak_kb / 1024])
print(f"{label}: wall {wall:.1f} s, solve {j['seconds']:.1f} s, {j['regions']} regions, "
      f"status {j['status']}, sets_hash {j['sets_hash']}, peak RSS MB per rank "
      f"{[round(x) for x in rss]}, regions per rank {j.get('regions_per_rank', [j['regions']])}")
if "exchanged_bytes" in j:
    levels = j["sent_bytes_per_level"]
    print(f"  exchanged {j['exchanged_bytes'] / 1e6:.1f} MB in all; active sets "
          f"{sum(levels) / 1e6:.1f} MB over {len(levels)} exchanges, per exchange (kB): "
          f"{[round(b / 1e3) for b in levels]}")
    print(f"  seconds in MPI calls per rank (moving data, waiting for the slowest): "
          f"{[round(x, 1) for x in j['mpi_seconds_per_rank']]}")
    print(f"  candidates classified before each exchange: {j['explored_per_level']}")
PY
}

/usr/bin/time -f "%e %M" -o "$WORK/time" "$BUILD/plcbc" "${SOLVE[@]}" --threads "$THREADS" \
  > "$WORK/one.json" 2> "$WORK/stderr" || true
read -r wall kb < "$WORK/time"
report "$WORK/one.json" "1 rank x $THREADS threads" "$wall" "$kb"
for k in "${RANKS[@]}"; do
  /usr/bin/time -f "%e %M" -o "$WORK/time" mpirun --oversubscribe -np "$k" "$BUILD/plcbc" \
    "${SOLVE[@]}" --threads 1 > "$WORK/ranks.json" 2> "$WORK/stderr" || true
  read -r wall kb < "$WORK/time"
  report "$WORK/ranks.json" "$k ranks x 1 thread" "$wall" "$kb"
done
