#!/usr/bin/env bash
# Bit-identity of board and host simulator (tools/sim): the simulator
# compiles a scenario into the run script the board embeds, runs it itself
# with --tlm, and the board runs it in QEMU on the same tables; the two
# "TLM <hex>" streams must be equal.
#
#   compare_with_sim.sh BOARD FW.elf TABLES.img SCENARIO.json MACHINE_ID_FILE STICKSLIP_SIM WORKDIR [OUTCOMES]
# MACHINE_ID_FILE holds the tables' machine id in hex (stickslip-fw-testdata
# writes demo.machine_id). OUTCOMES, comma-separated filter outcomes (slid,
# deferred, ...), must each occur in the run: equal streams prove nothing
# about a behaviour the scenario never reaches.
set -euo pipefail
board="$1" elf="$2" tables="$3" scenario="$4" id_file="$5" sim="$6" work="$7" outcomes="${8:-}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$work"
machine_id="$(cat "$id_file")"
"$sim" compile --scenario "$scenario" --machine-id "$machine_id" -o "$work/run.bin"
"$sim" run --tables "$tables" --scenario "$scenario" --machine-id "$machine_id" --tlm "$work/sim.tlm" --quiet \
  --out "$work/sim" >"$work/sim.out" 2>&1 || { echo "FAIL: stickslip-sim run failed:"; cat "$work/sim.out"; exit 1; }
for outcome in ${outcomes//,/ }; do
  grep -Eq "\"$outcome\": [1-9]" "$work/sim/summary.json" ||
    { echo "FAIL: the scenario never reaches outcome $outcome; it reached:"; sed -n '/"outcome_cycles"/,/}/p' "$work/sim/summary.json"; exit 1; }
done
exec bash "$here/compare_tlm.sh" "$board" "$elf" "$tables" "$work/run.bin" "$work" -- cat "$work/sim.tlm"
