#!/usr/bin/env bash
# Configures and builds trifuse in Release into build/ (Ninja and ccache when present).
# Extra arguments go to CMake, e.g. scripts/build.sh -DTRIFUSE_WITH_TORCH=OFF.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TRIFUSE_BUILD_DIR:-$root/build}"
generator=()
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >"$build.configure.log" 2>&1 || {
  cat "$build.configure.log" >&2
  exit 1
}
cmake --build "$build" --parallel "$(nproc)"
