#!/usr/bin/env bash
# tools/dev qemu [BOARD] [--fast] [--compare]: run the demo scenario, the paper's corner
# dig (tools/reference), on a board in QEMU and show its UART.
#
# Builds the board firmware and the host tools, generates the reference
# tables (stickslip-tables build) and compiles the scenario into a run script
# (stickslip-sim compile), writes both into the flash slots of a copy of the
# ELF (objcopy --update-section: no relink), and boots it:
#   qemu-system-arm -M BOARD -nographic -semihosting-config enable=on,target=native -kernel ELF
# BOARD: mps2-an385 (default) or mps2-an500. The board paces the cycle with
# SysTick in real time (10 ms); --fast adds -icount shift=0,sleep=off so
# that idle time is skipped. The full UART log goes to out/qemu/BOARD.log;
# the screen shows the log lines and every 100th telemetry line. --compare
# also runs the host simulator on the same tables and scenario and checks
# that the board's telemetry is bit-identical to it, cycle by cycle.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="$(nproc 2>/dev/null || echo 2)"
board="mps2-an385" fast=0 compare=0
for a in "$@"; do
  case "$a" in
    mps2-an385|mps2-an500) board="$a" ;;
    --fast) fast=1 ;;
    --compare) compare=1 ;;
    *) echo "usage: tools/dev qemu [mps2-an385|mps2-an500] [--fast] [--compare]" >&2; exit 2 ;;
  esac
done
say() { printf '\n== %s\n' "$*"; }

say "firmware for $board"
cmake --preset "$board" >/dev/null
cmake --build --preset "$board" -j"$jobs" --target stickslip-fw
say "host tools (release)"
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j"$jobs" --target stickslip-tables stickslip-sim

bin="$root/build/host-release/bin"
ref="tools/reference"
machine="$ref/machines/excavator-20t.json"
out="$root/out/qemu"
mkdir -p "$out"
say "tables and run script: paper-corner"
[ -f "$out/paper-corner.img" ] && [ "$out/paper-corner.img" -nt "$ref/sites/paper-corner.json" ] ||
  "$bin/stickslip-tables" build --site "$ref/sites/paper-corner.json" --machine "$machine" -o "$out/paper-corner.img"
"$bin/stickslip-sim" compile --scenario "$ref/scenarios/paper-corner.json" --machine "$machine" -o "$out/paper-corner.run"
elf="$out/stickslip-fw-$board-paper-corner.elf"
arm-none-eabi-objcopy --update-section ".table_image=$out/paper-corner.img" \
  --update-section ".run_script=$out/paper-corner.run" "build/$board/firmware/board/stickslip-fw.elf" "$elf"
echo "   $elf: tables at 0x00200000 ($(stat -c %s "$out/paper-corner.img") bytes), script at 0x001C0000"

qemu=(qemu-system-arm -M "$board" -nographic -semihosting-config enable=on,target=native -kernel "$elf")
[ "$fast" -eq 1 ] && qemu+=(-icount shift=0,sleep=off)
say "${qemu[*]}"
set +e
"${qemu[@]}" </dev/null | tr -d '\r' | tee "$out/$board.log" |
  awk '/^TLM / {if (n++ % 100 == 0) print substr($0, 1, 72) "..."; next} /^CST / {next} {print}'
rc=${PIPESTATUS[0]}
set -e
echo
echo "exit code $rc; $(grep -c '^TLM ' "$out/$board.log") telemetry lines in $out/$board.log"
if [ "$compare" -eq 1 ]; then
  say "host simulation of the same run"
  "$bin/stickslip-sim" run --tables "$out/paper-corner.img" --scenario "$ref/scenarios/paper-corner.json" \
    --machine "$machine" --tlm "$out/host.tlm" --quiet >/dev/null
  grep '^TLM ' "$out/$board.log" >"$out/$board.tlm" || true
  if cmp -s "$out/host.tlm" "$out/$board.tlm"; then
    echo "bit-identical: $(wc -l <"$out/host.tlm") cycles of telemetry, host and $board"
  else
    echo "DIFFERENT: $(cmp "$out/host.tlm" "$out/$board.tlm" 2>&1 | head -n1)"; exit 1
  fi
fi
exit "$rc"
