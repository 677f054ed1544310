#!/usr/bin/env bash
# Coupling benchmark (issue 4): the coupled aeroelastic residual against the flow-only residual
# on AGARD coarse and medium at M 0.96, as JSON in bench/results/coupling.json.
# Usage: bench/coupling_bench.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cmake --build "$build" --target bench_coupling > /dev/null
mkdir -p bench/results
"$build/bench/bench_coupling" coarse medium > bench/results/coupling.json
cat bench/results/coupling.json
