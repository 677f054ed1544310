#!/usr/bin/env bash
# Boundary benchmark (issue 6): the wall time of the whole AGARD 445.6 flutter boundary
# (examples/agard445, `aerohopf trace`, M 0.50-1.14 on `coarse` unless presets are given) divided
# by one steady solve at M 0.96 on the same grid, measured in one run of this script. Writes
# bench/results/trace_agard_<preset>.json: points, wall time, the ratio, the first point's share (the p-k
# eigen start) and the later points' mean cost in steady-solve equivalents.
# The steady reference is solved twice, before and after the trace, and the ratio uses their mean:
# on a shared machine one steady solve alone moved by 20-40 % between runs (steady_s_runs keeps both).
# With a point count N, the trace takes N - 1 equal steps over the case's Mach range instead of the
# case's step control (trace.mach_step = trace.max_step = the range / (N - 1); a failed or hard point still cuts the step, and the
# JSON then shows more points), and the JSON is
# trace_agard_<preset>_<N>pt.json: the issue's "for 20 points" measured, not counted.
# Usage: bench/trace_bench.sh [build dir] [preset] [points]   (e.g. build/release tiny, build/test coarse 20)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
preset=${2:-coarse}
points=${3:-}
cmake --build "$build" --target aerohopf > /dev/null
mkdir -p bench/results out
out="out/bench_trace_agard_$preset"
steps=()
name="$preset"
if [ -n "$points" ]; then
  step=$(POINTS="$points" python3 -c '
import os, tomllib
t = tomllib.load(open("examples/agard445/agard445.toml", "rb"))["trace"]
print(repr((t["mach_end"] - t["mach_start"]) / (int(os.environ["POINTS"]) - 1)))')
  steps=(--set trace.mach_step="$step" --set trace.max_step="$step")
  name="${preset}_${points}pt"
  out="${out}_${points}pt"
fi
rm -rf "$out" "out/bench_steady_agard_$preset" "out/bench_steady_agard_${preset}_after"
steady() {
  "$build/src/aerohopf" -q steady examples/agard445/agard445.toml --out "$1" --set grid.preset="$preset" \
    --set flow.mach=0.96
}
steady "out/bench_steady_agard_$preset"
"$build/src/aerohopf" -q trace examples/agard445/agard445.toml --out "$out" --set grid.preset="$preset" "${steps[@]}"
steady "out/bench_steady_agard_${preset}_after"
PRESET="$preset" NAME="$name" OUT="$out" python3 - <<'PY'
import csv, json, os
p, name, out = os.environ["PRESET"], os.environ["NAME"], os.environ["OUT"]
runs = [json.load(open(f"out/bench_steady_agard_{p}{sfx}/summary.json"))["wall_s"] for sfx in ("", "_after")]
steady = sum(runs) / len(runs)
trace = json.load(open(f"{out}/trace.json"))
rows = list(csv.DictReader(open(f"{out}/boundary.csv")))
later = [float(r["wall_s"]) for r in rows[1:]]
res = {
    "preset": p,
    "points": len(rows),
    "mach": [float(r["mach"]) for r in rows],
    "fsi": [float(r["fsi"]) for r in rows],
    "freq_ratio": [float(r["freq_ratio"]) for r in rows],
    "trace_wall_s": trace["wall_s"],
    "steady_s": steady,
    "steady_s_runs": runs,
    "boundary_over_steady": trace["wall_s"] / steady,
    "first_point_over_steady": float(rows[0]["wall_s"]) / steady if rows else None,
    "later_point_mean_over_steady": (sum(later) / len(later)) / steady if later else None,
    "stopped": trace["stopped"],
    "peak_rss_mb": trace["peak_rss_mb"],
}
json.dump(res, open(f"bench/results/trace_agard_{name}.json", "w"), indent=2)
print(json.dumps(res, indent=2))
PY
