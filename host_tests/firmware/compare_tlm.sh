#!/usr/bin/env bash
# Bit-identity of board and host: runs the same tables and run script on a
# board in QEMU and through a host program that prints the simulation's
# "TLM <hex>" lines, and compares the two streams line by line, with the
# warning output's changes and the incursion log's entries (OUT, INC lines,
# hal/common/zone_lines.hpp) in their places among them.
#
#   compare_tlm.sh BOARD FW.elf TABLES.img RUN.bin WORKDIR -- HOST_COMMAND...
# HOST_COMMAND's stdout is filtered to its TLM, OUT and INC lines.
set -euo pipefail
board="$1" elf="$2" tables="$3" script="$4" work="$5"; shift 5
[ "${1:-}" = "--" ] && shift
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$work"
host_tlm="$work/host.tlm" board_tlm="$work/$board.tlm"

"$@" >"$work/host.out" 2>"$work/host.err" || true
grep '^\(TLM\|OUT\|INC\) ' "$work/host.out" >"$host_tlm" || true
bash "$here/qemu_run.sh" --board "$board" --elf "$elf" --tables "$tables" --script "$script" \
  --log "$work/$board.log" --tlm "$board_tlm" --timeout 120 >/dev/null || true

n_host=$(grep -c '^TLM ' "$host_tlm" || true) n_board=$(grep -c '^TLM ' "$board_tlm" || true)
echo "host: $n_host TLM lines; $board: $n_board TLM lines" \
  "(OUT, INC: host $(grep -c '^OUT ' "$host_tlm" || true), $(grep -c '^INC ' "$host_tlm" || true);" \
  "$board $(grep -c '^OUT ' "$board_tlm" || true), $(grep -c '^INC ' "$board_tlm" || true))"
if [ "$n_host" -lt 10 ]; then
  echo "FAIL: the host run printed too few TLM lines to compare"; cat "$work/host.err"; exit 1
fi
if cmp -s "$host_tlm" "$board_tlm"; then
  echo "PASS: $n_board cycles bit-identical ($(sha256sum <"$board_tlm" | cut -c1-16))"
  exit 0
fi
line=$(cmp "$host_tlm" "$board_tlm" 2>&1 | sed -n 's/.*line \([0-9]*\).*/\1/p' | head -n1)
echo "FAIL: the telemetry differs, first at line ${line:-?} of the stream"
echo "host : $(sed -n "${line:-1}p" "$host_tlm")"
echo "board: $(sed -n "${line:-1}p" "$board_tlm")"
grep -v '^TLM \|^CST ' "$work/$board.log" | head -n 20
exit 1
