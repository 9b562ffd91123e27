#!/usr/bin/env bash
# The run script's k takes effect on a board, as in the simulator: the
# scenario (k = 0.5 m) and the same scenario at --k 0.1 are compiled by the
# simulator, run on the board and in the simulator; each pair must be bit-
# identical, the board must say which k it used, and the board's own
# telemetry must show the bucket, on its way down, stopped above 0.5 m at
# k = 0.5 where at 0.1 it came closer than 0.4 m. (The floor's codes step
# by a voxel, 0.2 m: the bucket stops at 0.63 m and 0.23 m.)
#
#   check_k_on_board.sh BOARD FW.elf TABLES.img SCENARIO.json MACHINE_ID_FILE STICKSLIP_SIM WORKDIR
set -euo pipefail
board="$1" elf="$2" tables="$3" scenario="$4" id_file="$5" sim="$6" work="$7"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$work"
machine_id="$(cat "$id_file")"

# The bucket's smallest clearance (µm) in a TLM file from cycle 100 on (the
# descent): the signed LE int32 at byte 93 of each record, link 4's entry
# (core/cycle/telemetry_codec.cpp).
bucket_min_clearance_um() {
  local min=2147483647 line hex v n=0
  while read -r line; do
    n=$((n + 1))
    [ "$n" -le 100 ] && continue
    hex="${line:4+186:8}"
    v=$((16#${hex:6:2}${hex:4:2}${hex:2:2}${hex:0:2}))
    [ "$v" -ge 2147483648 ] && v=$((v - 4294967296))
    [ "$v" -lt "$min" ] && min="$v"
  done < <(grep '^TLM ' "$1")
  echo "$min"
}

run_case() {  # NAME K_ARGS... : compile, run on the board and in the simulator, compare
  local name="$1"; shift
  "$sim" compile --scenario "$scenario" --machine-id "$machine_id" "$@" -o "$work/$name.run" >/dev/null
  "$sim" run --tables "$tables" --scenario "$scenario" --machine-id "$machine_id" "$@" --tlm "$work/$name.sim.tlm" \
    >"$work/$name.sim.out" 2>&1 || { echo "FAIL: stickslip-sim run failed:"; cat "$work/$name.sim.out"; exit 1; }
  bash "$here/qemu_run.sh" --board "$board" --elf "$elf" --tables "$tables" --script "$work/$name.run" \
    --log "$work/$name.uart" --tlm "$work/$name.board.tlm" --timeout 120 --exit 0 --reject "REJECTED" \
    --expect "clearance k $expect_k um from the run script" >"$work/$name.qemu" || { cat "$work/$name.qemu"; exit 1; }
  if ! cmp -s "$work/$name.sim.tlm" "$work/$name.board.tlm"; then
    echo "FAIL: $name: board and simulator telemetry differ"; exit 1
  fi
  grep -q "k = $expect_cm cm" "$work/$name.sim.out" || { echo "FAIL: $name: the simulator's report lacks k = $expect_cm cm"; exit 1; }
}

expect_k=500000 expect_cm=50.0 run_case k05
expect_k=100000 expect_cm=10.0 run_case k01 --k 0.1
far=$(bucket_min_clearance_um "$work/k05.board.tlm") near=$(bucket_min_clearance_um "$work/k01.board.tlm")
echo "$board: the bucket's least clearance on the way down: $far um at k = 0.5 m, $near um at k = 0.1 m ($(grep -c '^TLM ' "$work/k05.board.tlm") cycles each)"
[ "$far" -ge 500000 ] || { echo "FAIL: at k = 0.5 m the bucket came within $far um"; exit 1; }
[ "$near" -lt 400000 ] && [ "$near" -ge 100000 ] || { echo "FAIL: at k = 0.1 m the bucket stopped at $near um"; exit 1; }
echo "PASS"
