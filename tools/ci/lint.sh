#!/usr/bin/env bash
# The house rules that the compilers do not check:
#  1. every C++ file is formatted by the repository's .clang-format;
#  2. clang-tidy, with the checks chosen in .clang-tidy, on every runtime
#     source (core/, hal/, firmware/) that the host build compiles.
# Usage: tools/ci/lint.sh BUILD_DIR   (a tree configured with
# CMAKE_EXPORT_COMPILE_COMMANDS, as the host-clang preset is)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:?usage: lint.sh BUILD_DIR}"
cd "$root"

mapfile -t cxx < <(git ls-files '*.cpp' '*.hpp')
echo "format: ${#cxx[@]} files against .clang-format"
if ! clang-format --dry-run --Werror "${cxx[@]}"; then
  echo "FAIL: the files above are not formatted; run: clang-format -i \$(git ls-files '*.cpp' '*.hpp')"
  exit 1
fi

[ -f "$build/compile_commands.json" ] || { echo "FAIL: $build/compile_commands.json missing"; exit 1; }
# The boards' own sources are cross-compiled and not in a host database.
mapfile -t runtime < <(git ls-files 'core/*.cpp' 'hal/*.cpp' 'firmware/*.cpp' | grep -v -e '^hal/mps2/' -e '^firmware/board/')
echo "clang-tidy: ${#runtime[@]} runtime sources"
jobs="$(nproc 2>/dev/null || echo 2)"
# clang-tidy counts the warnings it suppressed in system headers on stderr;
# only its findings are worth printing.
set +e
printf '%s\n' "${runtime[@]}" | xargs -P "$jobs" -n 4 clang-tidy -p "$build" --quiet 2>&1 | grep -v ' warnings generated\.$'
status="${PIPESTATUS[1]}"
set -e
if [ "$status" -ne 0 ]; then echo "FAIL: clang-tidy findings above (checks: .clang-tidy)"; exit 1; fi
echo "lint: clean"
