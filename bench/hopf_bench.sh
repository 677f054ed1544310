#!/usr/bin/env bash
# Hopf benchmark (issue 5). AGARD 445.6 at M 0.96 (examples/agard445, `coarse` by default, or
# the presets given) and the CFD pitch-plunge aerofoil (examples/isogai) on two slabs, each in one
# run: the times of the steady solve, the eigen start (p-k transfer table and sweep) and the Hopf
# solve, the ratio Hopf / steady, Newton steps, GMRES per Newton step and peak memory per grid
# point (whole run, and each stage's own: steady, eigen start, Hopf), as JSON in
# bench/results/hopf_agard.json and bench/results/hopf_isogai.json. AGARD runs twice: with the
# defaults, and with the least-memory settings (<preset>_lean).
# Usage: bench/hopf_bench.sh [build dir] [AGARD presets...]   (e.g. build/release tiny coarse)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
shift || true
presets=("$@")
[ ${#presets[@]} -gt 0 ] || presets=(coarse)
cmake --build "$build" --target aerohopf > /dev/null
mkdir -p bench/results out
for p in "${presets[@]}"; do
  "$build/src/aerohopf" -q hopf examples/agard445/agard445.toml --out "out/bench_hopf_agard_$p" --set grid.preset=$p
  # The least-memory settings: no stored second-order Jacobian, a shorter Krylov basis.
  "$build/src/aerohopf" -q hopf examples/agard445/agard445.toml --out "out/bench_hopf_agard_${p}_lean" \
    --set grid.preset=$p --set hopf.newton_products=dual --set hopf.krylov_dim=10
done
for g in "33 17" "65 33"; do
  set -- $g
  "$build/src/aerohopf" -q hopf examples/isogai/isogai.toml --out "out/bench_hopf_$1x$2" \
    --set grid.n_around=$1 --set grid.n_normal=$2
done
PRESETS="${presets[*]}" python3 - <<'PY'
import json, os
keys = ("fsi", "freq_ratio", "newton_steps", "linear_iterations", "gmres_per_newton_step", "steady_s", "sweep_s",
        "hopf_s", "hopf_over_steady", "wall_s", "peak_rss_mb", "peak_bytes_per_point", "grid_points", "start")
phase = ("phase_peak_rss_mb", "phase_peak_bytes_per_point")
agard = {}
for p in os.environ["PRESETS"].split():
    for name in (p, p + "_lean"):
        h = json.load(open(f"out/bench_hopf_agard_{name}/hopf.json"))
        agard[name] = {k: h[k] for k in keys + ("mu", "rho_inf", "omega", "freq_hz") + tuple(k for k in phase if k in h)}
        agard[name]["start_over_steady"] = h["sweep_s"] / h["steady_s"]
    agard[p + "_lean"]["settings"] = {"hopf.newton_products": "dual", "hopf.krylov_dim": 10}
json.dump(agard, open("bench/results/hopf_agard.json", "w"), indent=2)
iso = {}
for g in ("33x17", "65x33"):
    h = json.load(open(f"out/bench_hopf_{g}/hopf.json"))
    iso[g] = {k: h[k] for k in keys + ("u_star",)}
json.dump(iso, open("bench/results/hopf_isogai.json", "w"), indent=2)
print(json.dumps({"agard": agard, "isogai": iso}, indent=2))
PY
