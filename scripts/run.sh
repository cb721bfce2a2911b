#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds in Release, then runs
# the project's most complete job.
#
# The main job will be `trifuse bench configs/experiments/quick.yaml` once the benchmark harness
# exists. Until then it is: simulate the quick tri-modal dataset (126 cases) and check it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
trifuse="${TRIFUSE_BUILD_DIR:-$root/build}/bin/trifuse"
out="${TRIFUSE_OUT:-$root/out}"

echo "main job: simulate configs/sim/quick.yaml -> $out/datasets/quick, then dataset check"
echo "(the benchmark harness, \`trifuse bench configs/experiments/quick.yaml\`, comes in a later issue)"
"$trifuse" simulate "$root/configs/sim/quick.yaml" --out "$out/datasets/quick" --overwrite "$@"
"$trifuse" dataset check "$out/datasets/quick"
"$trifuse" dataset info "$out/datasets/quick"
