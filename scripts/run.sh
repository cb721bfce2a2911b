#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds in Release, then runs
# the benchmark of the classical estimators on the quick profile (configs/experiments/geometric.yaml):
# simulates the quick dataset on first use (cached by content hash in out/cache), fits and tests
# acoustic trilateration, stereo triangulation and wake fitting under the paper's random split and
# unseen locations, writes out/bench/geometric/{metrics.json,predictions.csv,run.yaml} and prints
# the comparison table. Extra arguments go to `trifuse bench`, e.g. `scripts/run.sh --set seed=3`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
trifuse="${TRIFUSE_BUILD_DIR:-$root/build}/bin/trifuse"
out="${TRIFUSE_OUT:-$root/out}"
cd "$root"
"$trifuse" bench configs/experiments/geometric.yaml --out "$out/bench/geometric" --cache "$out/cache" "$@"
