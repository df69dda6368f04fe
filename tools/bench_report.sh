#!/usr/bin/env bash
# Benchmark of `brakefe report` over a results directory (default: out/, the default batch)
# and of `brakefe compare` over 100 cases (the strip cases of that directory copied to 100
# case directories, 5 reported rows each: peak, probe at the stop, a point, the average
# rise, a curve; the point row interpolates the stored fields). Prints the median of N runs
# (default 5). Release build:
#   cargo run --release -- batch --out out && tools/bench_report.sh out
set -euo pipefail
results="${1:-out}"
runs="${2:-5}"
bin="${BRAKEFE:-target/release/brakefe}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
time_of() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N); awk "BEGIN {print $t1 - $t0}"; }

for _ in $(seq "$runs"); do time_of "$bin" report "$results" --out "$work/report.html"; done | median > "$work/report.t"
echo "report of $(ls -d "$results"/*/summary.json | wc -l) cases: median $(cat "$work/report.t") s of $runs runs ($(du -h "$work/report.html" | cut -f1) HTML, $(ls "$work/report_plots" | wc -l) plots)"

mkdir -p "$work/many"
strips=( $(ls -d "$results"/strip2d-*-planar) )
printf 't,T\n0.5,310\n1.5,330\n2.5,345\n' > "$work/curve.csv"
{
  echo "case,quantity,value,unit,time,location,tolerance,source"
  for k in $(seq 0 99); do
    src="${strips[$((k % ${#strips[@]}))]}"
    name="bench-$k"
    mkdir -p "$work/many/$name"
    cp "$src/summary.json" "$src/history.csv" "$work/many/$name/"
    # the point row interpolates the stored fields: link them
    for f in "$src"/result.pvd "$src"/result_*.vtu; do ln -s "$(realpath "$f")" "$work/many/$name/"; done
    echo "$name,peak_temperature,400,K,,,1 K,bench"
    echo "$name,temperature,120,°C,stop,surface,2 %,bench"
    echo "$name,temperature,120,°C,1.0,r=$(python3 -c "import json;print(json.load(open('$src/summary.json'))['pad_band']['effective_radius'])") x=0.0015,2 K,bench"
    echo "$name,avg_surface_rise,50,K,,,5 %,bench"
    echo "$name,history,$work/curve.csv,K,,mid_plane,5 K,bench"
  done
} > "$work/many.csv"
# every row must be compared (exit 0 or 1), not stopped by an error (exit 2)
set +e
"$bin" compare "$work/many" --reported "$work/many.csv" --out "$work/cmp.csv" >/dev/null 2>"$work/cmp.err"
rc=$?
set -e
if [ "$rc" -gt 1 ]; then echo "compare failed (exit $rc):"; cat "$work/cmp.err"; exit 1; fi
for _ in $(seq "$runs"); do
  t0=$(date +%s.%N); "$bin" compare "$work/many" --reported "$work/many.csv" --out "$work/cmp.csv" >/dev/null || true; t1=$(date +%s.%N)
  awk "BEGIN {print $t1 - $t0}"
done | median > "$work/compare.t"
echo "compare over 100 cases ($(($(wc -l < "$work/many.csv") - 1)) rows): median $(cat "$work/compare.t") s of $runs runs"
