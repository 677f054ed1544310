#!/usr/bin/env bash
# Hopf benchmark on the CFD pitch-plunge aerofoil (examples/isogai) on two slabs: the times of
# the steady solve, the eigenvalue sweep and the Hopf solve (and their ratio), Newton steps,
# GMRES per step and peak memory, as JSON in bench/results/hopf_isogai.json.
# (Issue 5's AGARD coarse benchmark needs the faster eigen start; see the issue notes.)
# Usage: bench/hopf_bench.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cmake --build "$build" --target aerohopf > /dev/null
mkdir -p bench/results out
for g in "33 17" "65 33"; do
  set -- $g
  "$build/src/aerohopf" -q hopf examples/isogai/isogai.toml --out "out/bench_hopf_$1x$2" \
    --set grid.n_around=$1 --set grid.n_normal=$2
done
python3 - <<'PY'
import json
out = {}
for g in ("33x17", "65x33"):
    h = json.load(open(f"out/bench_hopf_{g}/hopf.json"))
    out[g] = {k: h[k] for k in ("fsi", "freq_ratio", "u_star", "newton_steps", "linear_iterations", "steady_s",
                                "sweep_s", "hopf_s", "hopf_over_steady", "wall_s", "peak_rss_mb")}
json.dump(out, open("bench/results/hopf_isogai.json", "w"), indent=2)
print(json.dumps(out, indent=2))
PY
