#!/usr/bin/env bash
# tools/ci/gcc_syntax_check.py on a tree of two units, one of which warns:
# it fails and prints the warning, names only that unit, and skips a unit
# whose object is newer than the stamp.
#   gcc_syntax_check_test.sh CHECKER CXX WORK_DIR
set -euo pipefail
checker="$1"; cxx="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"; cd "$work"
printf 'int clean() { return 0; }\n' > clean.cpp
printf 'int warns() { int unused_value = 1; return 0; }\n' > warns.cpp
entry() {  # file
  printf '{"directory": "%s", "command": "%s -DQUOTED=\\\\\\"a\\\\\\" -Wall -Werror -o %s.o -c %s/%s", "file": "%s/%s"}' \
    "$work" "$cxx" "$1" "$work" "$1" "$work" "$1"
}
printf '[\n%s,\n%s\n]\n' "$(entry clean.cpp)" "$(entry warns.cpp)" > compile_commands.json

fail() { echo "FAIL: $*"; exit 1; }
if python3 "$checker" "$work" -j2 > out.txt 2>&1; then fail "a unit warns and the check passed"; fi
grep -q 'unused_value' out.txt || fail "the compiler's warning is not printed: $(cat out.txt)"
grep -q -- '--- .*/clean.cpp' out.txt && fail "the clean unit is reported: $(cat out.txt)"
grep -q '2 units checked, 0 skipped (compiled fully), 1 failed' out.txt || fail "wrong summary: $(cat out.txt)"
[ ! -e warns.cpp.o ] || fail "-fsyntax-only wrote the object"

# The warning unit "compiled fully" after the stamp: skipped, and the rest is clean.
touch stamp; sleep 1; touch warns.cpp.o
python3 "$checker" "$work" --built-after stamp -j2 > out.txt 2>&1 || fail "the skipped unit still fails: $(cat out.txt)"
grep -q '1 units checked, 1 skipped' out.txt || fail "wrong summary: $(cat out.txt)"
echo "ok"
