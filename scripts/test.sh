#!/usr/bin/env bash
# Installs what is missing, builds (with tests), then runs every test with ctest.
#
#   scripts/test.sh [CTEST ARGS]             Release build in build/ (what CI runs)
#   scripts/test.sh --sanitize [CTEST ARGS]  ASan + UBSan on a Debug build (asserts, Eigen's and
#                                            libstdc++'s checks on) in build-sanitize/
#   scripts/test.sh --debug [CTEST ARGS]     Debug build in build-debug/
# TRIFUSE_BUILD_DIR overrides the build directory; TRIFUSE_CMAKE_ARGS adds CMake options (e.g.
# "-DTRIFUSE_WITH_TORCH=OFF"). docs/reliability.md gives the measured times of each.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode=release
case "${1:-}" in
  --sanitize) mode=sanitize; shift ;;
  --debug) mode=debug; shift ;;
esac
# -O1 keeps the physics tests to minutes; _GLIBCXX_ASSERTIONS bounds-checks the standard library.
debug_flags=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1 -D_GLIBCXX_ASSERTIONS")
cmake_args=(-DBUILD_TESTING=ON)
case "$mode" in
  sanitize)
    export TRIFUSE_BUILD_DIR="${TRIFUSE_BUILD_DIR:-$root/build-sanitize}"
    cmake_args+=("${debug_flags[@]}" -DTRIFUSE_SANITIZE=ON -DTRIFUSE_BUILD_BENCHMARKS=OFF)
    # Leak checking is off (LeakSanitizer also reports the process-lifetime caches of the
    # libraries: docs/reliability.md); every other finding aborts the test that triggered it.
    export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}"
    export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
    ;;
  debug)
    export TRIFUSE_BUILD_DIR="${TRIFUSE_BUILD_DIR:-$root/build-debug}"
    cmake_args+=("${debug_flags[@]}" -DTRIFUSE_BUILD_BENCHMARKS=OFF)
    ;;
esac
# shellcheck disable=SC2206
cmake_args+=(${TRIFUSE_CMAKE_ARGS:-})
"$root/scripts/setup.sh"
"$root/scripts/build.sh" "${cmake_args[@]}"
cd "${TRIFUSE_BUILD_DIR:-$root/build}"
extra=()
# The install test builds a consumer without the sanitizer runtime, which cannot link ASan objects.
[ "$mode" = sanitize ] && extra=(--label-exclude install)
ctest --output-on-failure --parallel "$(nproc)" "${extra[@]}" "$@"
