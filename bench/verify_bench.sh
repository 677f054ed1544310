#!/usr/bin/env bash
# Time-marching benchmark (issue 7): on AGARD 445.6 (examples/agard445, M 0.96, `coarse` unless a
# preset is given), one run of `aerohopf verify`: the Hopf route (set-up, steady flow, p-k eigen
# start, Hopf solve), then the time-marching flutter search of two CVODE transients of 5 periods
# at 0.95 and 1.05 times the critical density ratio, interpolated to neutral damping. Writes
# bench/results/verify_agard_<preset>.json: the two routes' flutter points, their costs and the
# ratios transients / Hopf route and transients / Hopf solve.
# Usage: bench/verify_bench.sh [build dir] [preset] [existing verify output dir, to skip the run]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
preset=${2:-coarse}
out=${3:-}
mkdir -p bench/results out
if [ -z "$out" ]; then
  cmake --build "$build" --target aerohopf > /dev/null
  out="out/bench_verify_agard_$preset"
  rm -rf "$out"
  "$build/src/aerohopf" -q verify examples/agard445/agard445.toml --out "$out" --set grid.preset="$preset"
fi
PRESET="$preset" OUT="$out" python3 - <<'PY'
import json, os
p, out = os.environ["PRESET"], os.environ["OUT"]
v = json.load(open(f"{out}/verify.json"))
runs = [json.load(open(f"{out}/{r['dir']}/transient.json")) for r in v["runs"]]
keys = ("mach", "mu_hopf", "omega_hopf", "mu_tm", "omega_tm", "rel_diff_mu", "rel_diff_omega", "damping_sign_change",
        "growth_rates", "frequencies", "hopf_s", "hopf_solve_s", "eigen_start_s", "transients_s", "transient_over_hopf",
        "transient_over_hopf_solve", "wall_s")
res = {"preset": p, **{k: v[k] for k in keys if k in v}}
res["transient_steps"] = [r["steps"] for r in runs]
res["transient_wall_s"] = [r["wall_s"] for r in runs]
json.dump(res, open(f"bench/results/verify_agard_{p}.json", "w"), indent=2)
print(json.dumps(res, indent=2))
PY
