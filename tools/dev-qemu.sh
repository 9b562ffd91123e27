#!/usr/bin/env bash
# tools/dev qemu [BOARD] [--fast] [--compare]: run the demo scenario, the paper's corner
# dig (tools/reference), on a board in QEMU and show its UART.
# tools/dev qemu --live [BOARD] [--port P]: the same board and tables, with the operator
# live on the board's link UART (UART1) over TCP instead of the scenario's phases.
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
#
# --live compiles the scenario as a live script (stickslip-sim compile --live:
# run script byte 76 = 1; its phases only set the duration) and adds
#   -serial mon:stdio -serial tcp:127.0.0.1:P,server=on,wait=off,nodelay=on
# so UART0 stays the console on stdio and UART1, the link, listens on TCP
# port P (default 47000). Drive it with a station that speaks COBS frames over
# TCP (stickslip-operator --tcp 127.0.0.1:P); the board's link is timed out
# until the first good frame, so acknowledge at neutral first. Each frame the
# board received is on the log as "RXF <cycle> <hex>" (docs/firmware.md). A
# live run is real time; --fast and --compare are for scripted runs only (the
# live run's bit-for-bit proof is the test fw_BOARD_live_link_bit_identical_to_host).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="$(nproc 2>/dev/null || echo 2)"
board="mps2-an385" fast=0 compare=0 live=0 port=47000
usage() {
  echo "usage: tools/dev qemu [mps2-an385|mps2-an500] [--fast] [--compare]" >&2
  echo "       tools/dev qemu --live [mps2-an385|mps2-an500] [--port P]" >&2
  exit 2
}
while [ $# -gt 0 ]; do
  case "$1" in
    mps2-an385|mps2-an500) board="$1" ;;
    --fast) fast=1 ;;
    --compare) compare=1 ;;
    --live) live=1 ;;
    --port)
      [ $# -ge 2 ] || usage
      port="$2"; shift ;;
    *) usage ;;
  esac
  shift
done
if [ "$live" -eq 1 ] && { [ "$fast" -eq 1 ] || [ "$compare" -eq 1 ]; }; then
  echo "tools/dev qemu: --live runs in real time against a live station: no --fast or --compare" >&2; exit 2
fi
if ! [[ "$port" =~ ^[0-9]+$ ]] || [ "$port" -lt 1 ] || [ "$port" -gt 65535 ]; then
  echo "tools/dev qemu: --port expects a TCP port 1..65535, found '$port'" >&2; exit 2
fi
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
live_flag=()
[ "$live" -eq 1 ] && live_flag=(--live)
"$bin/stickslip-sim" compile --scenario "$ref/scenarios/paper-corner.json" --machine "$machine" \
  -o "$out/paper-corner.run" "${live_flag[@]}"
elf="$out/stickslip-fw-$board-paper-corner.elf"
arm-none-eabi-objcopy --update-section ".table_image=$out/paper-corner.img" \
  --update-section ".run_script=$out/paper-corner.run" "build/$board/firmware/board/stickslip-fw.elf" "$elf"
echo "   $elf: tables at 0x00200000 ($(stat -c %s "$out/paper-corner.img") bytes), script at 0x001C0000"

qemu=(qemu-system-arm -M "$board" -nographic -semihosting-config enable=on,target=native -kernel "$elf")
[ "$fast" -eq 1 ] && qemu+=(-icount shift=0,sleep=off)
if [ "$live" -eq 1 ]; then
  qemu+=(-serial mon:stdio -serial "tcp:127.0.0.1:$port,server=on,wait=off,nodelay=on")
  station_id="$(od -An -tx4 -j64 -N4 "$out/paper-corner.run" | tr -d ' ')"
  machine_id="$(od -An -tx4 -j16 -N4 "$out/paper-corner.img" | tr -d ' ')"  # the image header's machine id
  say "live: the operator link listens on TCP 127.0.0.1:$port (the board's UART1)"
  echo "   drive it with: stickslip-operator --tcp 127.0.0.1:$port"
  echo "   or from the browser: stickslip-station --tables $out/paper-corner.img --tcp 127.0.0.1:$port \\"
  echo "     --board-tlm $out/$board.log --site $ref/sites/paper-corner.json (docs/station.md)"
  echo "   (COBS-framed command frames, docs/link-format.md: source ID 0x$station_id, the run script's"
  echo "   station; destination ID 0x$machine_id, the tables' machine). The link is timed out until the"
  echo "   first good frame: acknowledge at neutral to start. The run lasts the scenario's duration;"
  echo "   the RXF lines in $out/$board.log hold every frame the board received."
fi
say "${qemu[*]}"
set +e
"${qemu[@]}" </dev/null | tr -d '\r' | tee "$out/$board.log" |
  awk '/^TLM / {if (n++ % 100 == 0) print substr($0, 1, 72) "..."; next} /^CST / {next}
       /^RXF / {if (r++ % 100 == 0) print; next} {print}'
rc=${PIPESTATUS[0]}
set -e
echo
echo "exit code $rc; $(grep -c '^TLM ' "$out/$board.log") telemetry lines in $out/$board.log"
if [ "$compare" -eq 1 ]; then
  say "host simulation of the same run"
  "$bin/stickslip-sim" run --tables "$out/paper-corner.img" --scenario "$ref/scenarios/paper-corner.json" \
    --machine "$machine" --tlm "$out/host.tlm" --quiet >/dev/null
  grep '^\(TLM\|OUT\|INC\) ' "$out/$board.log" >"$out/$board.tlm" || true
  if cmp -s "$out/host.tlm" "$out/$board.tlm"; then
    echo "bit-identical: $(wc -l <"$out/host.tlm") cycles of telemetry, host and $board"
  else
    echo "DIFFERENT: $(cmp "$out/host.tlm" "$out/$board.tlm" 2>&1 | head -n1)"; exit 1
  fi
fi
exit "$rc"
