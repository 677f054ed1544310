#!/usr/bin/env bash
# Scale benchmark: AGARD 445.6 at M 0.96 (examples/agard445, Osher, defaults) on the grid presets
# given (default: tiny coarse medium), each in one run of `aerohopf steady` and one of a cold
# `aerohopf hopf` (steady flow, automatic p-k start, Hopf solve; nothing supplied). Per preset:
#   - steady: Newton steps, GMRES per step (all, and the Newton steps at CFL >= 1000), wall time,
#     peak memory per grid point, cost per grid point per order of residual drop relative to
#     coarse's;
#   - hopf: each stage's wall time, the cold Hopf point in steady-solve equivalents of the same
#     run, the Hopf solve alone over the steady solve, GMRES per Hopf Newton step, peak memory
#     per grid point (whole run and each stage), FSI and frequency ratio.
# With --boundary PRESET, also the boundary from M 0.5 to 1.14 (aerohopf trace) on that preset, in
# steady-solve equivalents of the same preset's steady run. Results: bench/results/scale.json
# (merged into an existing file, so presets run at different times accumulate).
# `fine` is a long case (hours on 2 cores); run it in the background, and after a kill run the same
# command with --resume, which keeps the finished steady runs and resumes `hopf` and `trace` from
# their checkpoints:
#   nohup bench/scale_bench.sh build/release fine --resume > out/scale_fine.log 2>&1 &
# Usage: bench/scale_bench.sh [build dir] [presets...] [--boundary PRESET] [--resume]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
shift || true
presets=()
boundary=""
resume=""
while [ $# -gt 0 ]; do
  case "$1" in
    --boundary) boundary=$2; shift 2 ;;
    --resume) resume=--resume; shift ;;
    *) presets+=("$1"); shift ;;
  esac
done
[ ${#presets[@]} -gt 0 ] || [ -n "$boundary" ] || presets=(tiny coarse medium)
if [ ! -x "$build/src/aerohopf" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build "$build" --target aerohopf > /dev/null
mkdir -p bench/results out
bin="$build/src/aerohopf"
case_file=examples/agard445/agard445.toml
for p in "${presets[@]}"; do
  [ -n "$resume" ] && [ -f "out/scale_steady_$p/summary.json" ] ||
    "$bin" steady "$case_file" --out "out/scale_steady_$p" --set grid.preset=$p | tee "out/scale_steady_$p.log"
  "$bin" hopf "$case_file" --out "out/scale_hopf_$p" --set grid.preset=$p $resume | tee ${resume:+-a} "out/scale_hopf_$p.log"
done
if [ -n "$boundary" ]; then
  [ -f "out/scale_steady_$boundary/summary.json" ] ||
    "$bin" steady "$case_file" --out "out/scale_steady_$boundary" --set grid.preset=$boundary
  "$bin" trace "$case_file" --out "out/scale_trace_$boundary" --set grid.preset=$boundary $resume |
    tee ${resume:+-a} "out/scale_trace_$boundary.log"
fi
PRESETS="${presets[*]}" BOUNDARY="$boundary" python3 - <<'PY'
import csv, json, os

path = "bench/results/scale.json"
result = json.load(open(path)) if os.path.exists(path) else {}
result.setdefault("case", "AGARD 445.6, M 0.96, Osher, examples/agard445/agard445.toml defaults")
runs = result.setdefault("presets", {})


def steady_entry(p):
    s = json.load(open(f"out/scale_steady_{p}/summary.json"))
    hist = list(csv.DictReader(open(f"out/scale_steady_{p}/history.csv")))
    newton = [int(r["linear_iterations"]) for r in hist if int(r["order"]) == 2 and float(r["cfl"]) >= 1e3]
    points = json.load(open(f"out/scale_hopf_{p}/hopf.json"))["grid_points"] if os.path.exists(
        f"out/scale_hopf_{p}/hopf.json") else None
    e = {
        "newton_steps": s["newton_steps"],
        "gmres": s["linear_iterations"],
        "gmres_per_step": s["linear_iterations_per_step"],
        "gmres_per_newton_step_cfl_1e3": sum(newton) / max(1, len(newton)),
        "max_gmres_in_a_step": max(s["linear_iterations_per_step"]),
        "wall_s": s["wall_s"],
        "drop_orders": s["residual_drop_orders"],
        "peak_rss_mb": s["peak_rss_mb"],
        "cells": s["n_cells"],
    }
    if points:
        e["grid_points"] = points
        e["peak_bytes_per_point"] = s["peak_rss_mb"] * 1048576.0 / points
        e["seconds_per_point_per_order"] = s["wall_s"] / points / s["residual_drop_orders"]
    return e


def hopf_entry(p):
    h = json.load(open(f"out/scale_hopf_{p}/hopf.json"))
    e = {k: h[k] for k in ("fsi", "freq_ratio", "mu", "omega", "newton_steps", "linear_iterations",
                            "gmres_per_newton_step", "steady_s", "sweep_s", "hopf_s", "hopf_over_steady", "wall_s",
                            "peak_rss_mb", "peak_bytes_per_point", "grid_points") if k in h}
    for k in ("phase_peak_rss_mb", "phase_peak_bytes_per_point"):
        if k in h:
            e[k] = h[k]
    e["cold_hopf_in_steady_solves"] = h["wall_s"] / h["steady_s"]
    e["start_in_steady_solves"] = h["sweep_s"] / h["steady_s"]
    return e


for p in os.environ["PRESETS"].split():
    runs[p] = {"steady": steady_entry(p), "hopf": hopf_entry(p)}

b = os.environ.get("BOUNDARY")
if b:
    rows = list(csv.DictReader(open(f"out/scale_trace_{b}/boundary.csv")))
    st = json.load(open(f"out/scale_steady_{b}/summary.json"))
    tr = json.load(open(f"out/scale_trace_{b}/trace.json")) if os.path.exists(f"out/scale_trace_{b}/trace.json") else {}
    wall = tr.get("wall_s", sum(float(r.get("wall_s", 0.0)) for r in rows))
    result.setdefault("boundary", {})[b] = {
        "points": len(rows), "mach": [float(r["mach"]) for r in rows], "fsi": [float(r["fsi"]) for r in rows],
        "wall_s": wall, "steady_s": st["wall_s"], "in_steady_solves": wall / st["wall_s"]}

# Ratios within the run: medium and fine against coarse.
if "coarse" in runs:
    c = runs["coarse"]
    for p, r in runs.items():
        s, cs = r["steady"], c["steady"]
        r["vs_coarse"] = {
            "gmres_per_newton_step": s["gmres_per_newton_step_cfl_1e3"] / cs["gmres_per_newton_step_cfl_1e3"],
            "hopf_gmres_per_newton_step": r["hopf"]["gmres_per_newton_step"] / c["hopf"]["gmres_per_newton_step"],
        }
        if "seconds_per_point_per_order" in s and "seconds_per_point_per_order" in cs:
            r["vs_coarse"]["steady_cost_per_point_per_order"] = (
                s["seconds_per_point_per_order"] / cs["seconds_per_point_per_order"])
json.dump(result, open(path, "w"), indent=2)
print(json.dumps(result, indent=2))
PY
