#!/usr/bin/env bash
# The live operator link, proven bit for bit: boots the board with a live run
# script (operator source byte 76 = 1) in QEMU, its link UART on TCP, drives
# it with the test station (a few hundred command frames, with corrupted,
# repeated, misaddressed, cut and garbage bytes between them), then replays
# what the board received into the host simulation and compares
# (live_replay_check.cpp says what is checked).
#
#   check_live_link.sh BOARD FW.elf TABLES.img SCENARIO.json MACHINE_ID_FILE STICKSLIP_SIM STATION CHECK WORKDIR
#
# QEMU runs with -icount shift=0,sleep=on: the cycle's work is counted in
# instructions (1 ns each), so host load can never make the board overrun,
# while the idle time between cycles passes in real time, so the station
# talks to a board that keeps its 10 ms period.
set -euo pipefail
board="$1" elf="$2" tables="$3" scenario="$4" id_file="$5" sim="$6" station="$7" check="$8" work="$9"
mkdir -p "$work"
machine_id="$(cat "$id_file")"
"$sim" compile --scenario "$scenario" --machine-id "$machine_id" -o "$work/live.run" >/dev/null
station_id="$(od -An -tx4 -j64 -N4 "$work/live.run" | tr -d ' ')"
period_us="$((16#$(od -An -tx4 -j12 -N4 "$work/live.run" | tr -d ' ')))"
arm-none-eabi-objcopy --update-section ".table_image=$tables" --update-section ".run_script=$work/live.run" \
  "$elf" "$work/fw.elf"

qemu_pid=""
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null || true' EXIT

# Starts QEMU on a free port (the port is picked from the process id and
# moved on if taken); sets qemu_pid and port.
start_qemu() {
  local attempt
  for attempt in 0 1 2 3 4 5 6 7; do
    port=$((20000 + ($$ * 7 + attempt * 911 + run * 3571) % 40000))
    timeout 120 qemu-system-arm -M "$board" -nographic -semihosting-config enable=on,target=native \
      -kernel "$work/fw.elf" -serial mon:stdio -serial "tcp:127.0.0.1:$port,server=on,wait=off,nodelay=on" \
      -icount shift=0,sleep=on </dev/null >"$work/board.raw" 2>"$work/qemu.err" &
    qemu_pid=$!
    sleep 0.3
    if kill -0 "$qemu_pid" 2>/dev/null || ! grep -q "Address already in use\|Failed to bind" "$work/qemu.err"; then
      return 0
    fi
    wait "$qemu_pid" || true
    qemu_pid=""
  done
  echo "FAIL: no free TCP port for QEMU's link UART"; cat "$work/qemu.err"; exit 1
}

# Idle time passes in real time, so a host that stalls QEMU for more than a
# period makes the board overrun, and for more than the watchdog's 8 periods
# ends the run (NMI): the host's fault, not the board's. Such a run is run
# again, at most twice; any other outcome is checked.
for run in 1 2 3; do
  start_qemu
  echo "== $board live, run $run: qemu-system-arm ... -serial tcp:127.0.0.1:$port,server=on,wait=off,nodelay=on -icount shift=0,sleep=on"
  station_rc=0
  "$station" --tcp "127.0.0.1:$port" --station-id "$station_id" --machine-id "${machine_id#0x}" --frames 300 \
    --period-us "$period_us" --returns "$work/returns.txt" --expect "$work/expect.txt" || station_rc=$?
  qemu_rc=0
  wait "$qemu_pid" || qemu_rc=$?
  qemu_pid=""
  tr -d '\r' <"$work/board.raw" >"$work/board.log"
  stalled=0
  [ "$qemu_rc" -eq 4 ] && grep -q "^FAULT watchdog: exception 2 " "$work/board.log" && stalled=1
  grep -q "^RUN END .* overruns=[1-9]" "$work/board.log" && stalled=1
  [ "$stalled" -eq 1 ] || break
  echo "   the host stalled QEMU? ($(grep -m1 '^FAULT watchdog\|^RUN END' "$work/board.log"))"
done
grep -v '^TLM \|^CST \|^RXF ' "$work/board.log" | head -n 20
[ -s "$work/qemu.err" ] && { echo "-- qemu stderr:"; head -n 5 "$work/qemu.err"; }
echo "station exit $station_rc, board exit $qemu_rc (1: the run ended with link_timeout latched)"
[ "$station_rc" -eq 0 ] || { echo "FAIL: the station could not send all its frames"; exit 1; }
[ "$qemu_rc" -eq 1 ] || { echo "FAIL: board exit code $qemu_rc, expected 1"; exit 1; }
exec "$check" --tables "$tables" --script "$work/live.run" --board-log "$work/board.log" \
  --returns "$work/returns.txt" --expect "$work/expect.txt"
