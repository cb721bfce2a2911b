#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds in Release, then runs
# the benchmark of configs/experiments/quick.yaml on the quick profile: simulates the quick dataset
# on first use (cached by content hash in out/cache), fits and tests the three classical
# estimators, the tri-modal network (trained in fit(), cached in out/cache/fits) and two fusion
# pipelines under the paper's random split and unseen locations, writes
# out/bench/quick/{metrics.json,predictions.csv,run.yaml,report.md,figures/} and prints the
# comparison table. TRIFUSE_MAIN=geometric runs configs/experiments/geometric.yaml instead.
# Extra arguments go to `trifuse bench`, e.g. `scripts/run.sh --set seed=3`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
trifuse="${TRIFUSE_BUILD_DIR:-$root/build}/bin/trifuse"
out="${TRIFUSE_OUT:-$root/out}"
cd "$root"
main="${TRIFUSE_MAIN:-quick}"
# LibTorch's OpenMP threads yield instead of spinning when the machine is shared.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
"$trifuse" bench "configs/experiments/$main.yaml" --out "$out/bench/$main" --cache "$out/cache" "$@"
