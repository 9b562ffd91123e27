#!/usr/bin/env bash
# The three reference digs (tools/reference: the paper's corner, trench and
# wave sites, the 20-t excavator) on both boards in QEMU, as
# OUT_DIR/reference_digs.md:
#   - each site's table image, built by stickslip-tables, must fit the
#     boards' 2 MiB table slot;
#   - each scenario, compiled by `stickslip-sim compile` into a run script,
#     runs on the board from boot to its last cycle;
#   - every cycle's telemetry line must equal the simulator's
#     (`stickslip-sim run --tlm`): host and boards bit-identical over the
#     whole dig;
#   - instructions per cycle (QEMU -icount shift=0, CST ticks x 40): max,
#     the cycle it happened in, and mean.
#
#   tools/firmware_reference_digs.sh BOARD_BUILD_ROOT HOST_RELEASE_BUILD OUT_DIR
# BOARD_BUILD_ROOT holds mps2-an385/ and mps2-an500/ (board preset builds);
# HOST_RELEASE_BUILD has bin/stickslip-tables and bin/stickslip-sim.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -eq 3 ] || { echo "usage: $0 BOARD_BUILD_ROOT HOST_RELEASE_BUILD OUT_DIR" >&2; exit 2; }
boards_dir="$1" host="$2" out="$3"
tables="$host/bin/stickslip-tables" sim="$host/bin/stickslip-sim"
for tool in "$tables" "$sim"; do
  [ -x "$tool" ] || { echo "firmware_reference_digs.sh: $tool not built" >&2; exit 2; }
done
ref="$root/tools/reference"
machine="$ref/machines/excavator-20t.json"
slot_bytes=2097152  # linker/: FLASH_TABLES
mkdir -p "$out"
report="$out/reference_digs.md"
failed=0

{
  echo "# The reference digs on the boards"
  echo
  echo "Whole scripted digs in QEMU (-icount shift=0; one CST tick = 40 instructions), each cycle's"
  echo "telemetry compared with the simulator's. Measured by tools/firmware_reference_digs.sh."
  echo
  echo "| dig | image bytes | fits the slot | board | cycles | bit-identical | max instructions (cycle) | mean |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- |"
} >"$report"

for dig in corner trench wave; do
  site="$ref/sites/paper-$dig.json" scenario="$ref/scenarios/paper-$dig.json"
  image="$out/paper-$dig.img" script="$out/paper-$dig.run"
  "$tables" build --site "$site" --machine "$machine" -o "$image" --quiet >"$out/paper-$dig.tables.txt"
  bytes=$(stat -c %s "$image")
  fits=yes
  if [ "$bytes" -gt "$slot_bytes" ]; then fits=no; failed=1; fi
  "$sim" compile --scenario "$scenario" --machine "$machine" -o "$script" >/dev/null
  "$sim" run --tables "$image" --scenario "$scenario" --machine "$machine" --tlm "$out/paper-$dig.sim.tlm" \
    --out "$out/sim-$dig" --quiet >/dev/null
  for board in mps2-an385 mps2-an500; do
    log="$out/$board-paper-$dig.log"
    bash "$root/host_tests/firmware/qemu_run.sh" --board "$board" \
      --elf "$boards_dir/$board/firmware/board/stickslip-fw.elf" --tables "$image" --script "$script" \
      --log "$log" --exit 0 --timeout 1200 >/dev/null || failed=1
    same=yes
    cmp -s <(grep '^TLM ' "$out/paper-$dig.sim.tlm") <(grep '^TLM ' "$log") || { same=no; failed=1; }
    cost=$(grep '^CST ' "$log" | awk '{n++; s += $2; if ($2 > m) {m = $2; at = n}}
      END {printf "%d | %d (%d) | %d", n, m * 40, at, n ? s * 40 / n : 0}')
    cycles="${cost%% |*}" rest="${cost#* | }"
    echo "| $dig | $bytes | $fits | $board | $cycles | $same | $rest |" >>"$report"
  done
done

cat "$report"
exit "$failed"
