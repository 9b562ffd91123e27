#!/usr/bin/env bash
# Warning zones on a board: the telemetry with its OUT and INC lines
# bit-identical to the simulator (compare_with_sim.sh), the run reaching the
# warning and the stop zones with incursions logged, and the warning output
# really written to the board's LEDs: the changes of the FPGA I/O LED0
# register, as QEMU's device model traced its writes, are the OUT lines'.
#
#   check_warning_zones.sh BOARD FW.elf TABLES.img SCENARIO.json MACHINE_ID_FILE STICKSLIP_SIM WORKDIR
set -euo pipefail
board="$1" elf="$2" tables="$3" work="$7"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bash "$here/compare_with_sim.sh" "$@"

stream="$work/sim.tlm"
n_inc=$(grep -c '^INC ' "$stream" || true)
echo "$n_inc INC lines; OUT lines: $(grep '^OUT ' "$stream" | cut -d' ' -f2 | sort | uniq -c | tr '\n' ' ')"
[ "$n_inc" -ge 1 ] || { echo "FAIL: no incursion was logged"; exit 1; }
grep -q '^OUT zone=warning lamp=1$' "$stream" || { echo "FAIL: the warning lamp never lit"; exit 1; }
grep -q '^OUT zone=stop lamp=2$' "$stream" || { echo "FAIL: the stop lamp never lit"; exit 1; }
grep -q '^INC .* zone=warning ' "$stream" || { echo "FAIL: no warning incursion"; exit 1; }

# The LED register as the device saw it (QEMU's trace of the FPGA I/O).
trace="$work/fpgaio.trace"
bash "$here/qemu_run.sh" --board "$board" --elf "$elf" --tables "$tables" --script "$work/run.bin" \
  --qemu-arg -d --qemu-arg trace:mps2_fpgaio_write --qemu-arg -D --qemu-arg "$trace" --timeout 120 >/dev/null || true
[ -s "$trace" ] || { echo "FAIL: QEMU traced no FPGA I/O write (is the trace event built in?)"; exit 1; }
# Writes to LED0 (offset 0), consecutive repeats dropped, against the OUT lines' lamp values.
grep 'mps2_fpgaio_write' "$trace" | sed -n 's/.*offset 0x0 data 0x\([0-9a-f]*\).*/\1/p' |
  while read -r v; do echo $(( 16#$v & 3 )); done | uniq >"$work/led.writes"
grep '^OUT ' "$stream" | sed 's/.*lamp=//' >"$work/out.lamps"
if ! cmp -s "$work/led.writes" "$work/out.lamps"; then
  echo "FAIL: the LED register's changes differ from the OUT lines"
  paste "$work/led.writes" "$work/out.lamps" | head -n 20
  exit 1
fi
echo "PASS: $(wc -l <"$work/out.lamps") warning output changes on the LEDs, as the OUT lines say"
