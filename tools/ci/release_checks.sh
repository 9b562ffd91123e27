#!/usr/bin/env bash
# CI's gcc release tree (tools/dev test, after the clang tree ran every test):
#   release_checks.sh BUILD_DIR [JOBS] [ctest args...]
# Configures the host-release preset into BUILD_DIR without the boards, builds
# (-O3, warnings as errors) only stickslip_release_checks, the programs the
# tests labelled closed_loop and campaign run (host_tests/CMakeLists.txt),
# checks every other host unit with gcc -fsyntax-only (gcc's warnings are not
# clang's; tools/ci/gcc_syntax_check.py says what that misses), then runs those
# tests: the reference digs, seed sweeps and campaign samples need -O3.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$1"
jobs="${2:-$(nproc 2>/dev/null || echo 2)}"
shift $(($# < 2 ? $# : 2))
labels='closed_loop|campaign'

cd "$root"
cmake --preset host-release -B "$build" -DSTICKSLIP_BOARD_TESTS=OFF >/dev/null
# Objects newer than this were compiled fully by the build below.
stamp="$build/release-checks.stamp"
touch "$stamp"
sleep 1  # file times can be coarse: an object compiled now must be newer
cmake --build "$build" -j"$jobs" --target stickslip_release_checks
python3 "$here/gcc_syntax_check.py" "$build" --built-after "$stamp" -j"$jobs"
python3 "$here/release_programs_built.py" "$build" "$labels"
ctest --test-dir "$build" -j"$jobs" -L "$labels" --output-on-failure --no-tests=error --timeout 600 "$@"
