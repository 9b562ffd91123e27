#!/usr/bin/env bash
# Bit-identity of board and host simulator (tools/sim): the simulator
# compiles a scenario into the run script the board embeds, runs it itself
# with --tlm, and the board runs it in QEMU on the same tables; the two
# "TLM <hex>" streams must be equal.
#
#   compare_with_sim.sh BOARD FW.elf TABLES.img SCENARIO.json MACHINE_ID_FILE STICKSLIP_SIM WORKDIR
# MACHINE_ID_FILE holds the tables' machine id in hex (stickslip-fw-testdata
# writes demo.machine_id).
set -euo pipefail
board="$1" elf="$2" tables="$3" scenario="$4" id_file="$5" sim="$6" work="$7"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$work"
machine_id="$(cat "$id_file")"
"$sim" compile --scenario "$scenario" --machine-id "$machine_id" -o "$work/run.bin"
"$sim" run --tables "$tables" --scenario "$scenario" --machine-id "$machine_id" --tlm "$work/sim.tlm" --quiet \
  >"$work/sim.out" 2>&1 || { echo "FAIL: stickslip-sim run failed:"; cat "$work/sim.out"; exit 1; }
exec bash "$here/compare_tlm.sh" "$board" "$elf" "$tables" "$work/run.bin" "$work" -- cat "$work/sim.tlm"
