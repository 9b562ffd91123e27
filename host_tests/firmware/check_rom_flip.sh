#!/usr/bin/env bash
# The periodic ROM test on a board: runs the rom-flip probe (the controller,
# plus one bit of the table image flipped in flash after a cycle: see
# firmware/board/rom_flip_probe.cpp) in QEMU and checks on the UART that
#   - the loop stated its bound at boot ("reported within B cycles");
#   - the corruption was reported at cycle D with F < D <= F + B, where F is
#     the cycle after which the bit flipped;
#   - telemetry carries tables_invalid from cycle D to the end, and the run
#     ends with the fault latched (exit 1).
#
#   check_rom_flip.sh BOARD PROBE.elf TABLES.img RUN.bin
set -euo pipefail
board="$1" elf="$2" tables="$3" script="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
log="$work/uart.log"

bash "$here/qemu_run.sh" --board "$board" --elf "$elf" --tables "$tables" --script "$script" --log "$log" \
  --exit 1 --expect "rom probe: bit 4 of table byte" --expect "TABLES CORRUPTED at run time" \
  --expect "motion disabled" --reject "FAULT"

bound=$(sed -n 's/^rom test: .*reported within \([0-9]*\) cycles$/\1/p' "$log")
flip=$(sed -n 's/^rom probe: .* flipped after cycle \([0-9]*\)$/\1/p' "$log")
found=$(sed -n 's/^TABLES CORRUPTED at run time: .*(cycle \([0-9]*\),.*/\1/p' "$log")
[ -n "$bound" ] && [ -n "$flip" ] && [ -n "$found" ] || { echo "FAIL: bound '$bound', flip '$flip', report '$found'"; exit 1; }
echo "bit flipped after cycle $flip, reported at cycle $found: $(( found - flip )) cycles, bound $bound"
if [ "$found" -le "$flip" ] || [ $(( found - flip )) -gt "$bound" ]; then
  echo "FAIL: the report is outside (flip, flip + $bound]"; exit 1
fi

# Telemetry: the cycle is bytes 0..3 (LE), the fault byte 116; tables_invalid = 1.
bad=0
while read -r _ hex; do
  c=$(( 16#${hex:6:2}${hex:4:2}${hex:2:2}${hex:0:2} ))
  fault=$(( 16#${hex:232:2} ))
  if [ "$c" -ge "$found" ] && [ "$fault" -ne 1 ]; then echo "FAIL: cycle $c has fault $fault, not tables_invalid"; bad=1; fi
  if [ "$c" -lt "$found" ] && [ "$fault" -eq 1 ]; then echo "FAIL: cycle $c has tables_invalid before the report"; bad=1; fi
done < <(grep '^TLM ' "$log")
[ "$bad" -eq 0 ] || exit 1
echo "PASS"
