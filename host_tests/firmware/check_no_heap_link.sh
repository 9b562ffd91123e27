#!/usr/bin/env bash
# The target has no heap: a program that calls malloc and operator new must
# fail to link with the board's own link rules (firmware/board's
# stickslip-heap-probe target), and fail for exactly that reason.
set -uo pipefail
build_dir="$1"
out="$(cmake --build "$build_dir" --target stickslip-heap-probe 2>&1)"
rc=$?
if [ "$rc" -eq 0 ]; then
  echo "FAIL: a program using malloc and operator new linked for the target"; exit 1
fi
fail=0
for sym in "malloc" "operator new"; do
  if echo "$out" | grep -q "undefined reference to \`$sym"; then
    echo "ok: link refused: undefined reference to $sym"
  else
    echo "FAIL: the link failed, but not because $sym is undefined"; fail=1
  fi
done
[ "$fail" -eq 0 ] || echo "$out" | tail -n 20
exit "$fail"
