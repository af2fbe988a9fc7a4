#!/usr/bin/env bash
# Runs the whole benchmark suite (docs/benchmarks.md) and writes
#   bench/results/<machine>.csv   (one row per measurement)
#   bench/results/table1.md       (the paper's Table 1 beside ours; with --table1, the default)
#   bench/results/<machine>-<scene>.png  (speed against accuracy, via bench/plot.py)
# usage: bench/run.sh [BUILD_DIR] [MACHINE_NAME] [extra fluorosim_bench options...]
#   BUILD_DIR defaults to build/release; MACHINE_NAME to the host name.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
machine=${2:-$(hostname -s)}
shift $(( $# > 2 ? 2 : $# )) || true
bin="$build/bench/fluorosim_bench"
[ -x "$bin" ] || { echo "run.sh: $bin not built (cmake --build $build --target fluorosim_bench)" >&2; exit 1; }
mkdir -p bench/results
csv="bench/results/$machine.csv"
# One thread per CPU engine: the CPU-time medians are then stable on a shared machine. Two
# processes (Table 1 + auto; sweeps + stability) run side by side to use both of 2 cores.
"$bin" --suite table1,auto --threads 1 --csv "$csv.part1" --table1-md "bench/results/table1-$machine.md" "$@" \
  > "bench/results/$machine-table1.log" 2>&1 &
p1=$!
"$bin" --suite tradeoff,models,stability --threads 1 --csv "$csv.part2" "$@" > "bench/results/$machine-sweeps.log" 2>&1 &
p2=$!
rc=0
wait $p1 || rc=1
wait $p2 || rc=1
{ cat "$csv.part1"; tail -n +2 "$csv.part2"; } > "$csv"
rm -f "$csv.part1" "$csv.part2"
cp "bench/results/table1-$machine.md" bench/results/table1.md
/usr/bin/python3 bench/plot.py "$csv" bench/results
exit $rc
