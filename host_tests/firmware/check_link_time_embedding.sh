#!/usr/bin/env bash
# The link-time path into the slots: a board build configured with
# STICKSLIP_TABLE_IMAGE (embedded by the table tools' CMake function) and
# STICKSLIP_RUN_SCRIPT must boot with its tables and run its script with no
# objcopy step, and print the same telemetry as the host does for them.
#
#   check_link_time_embedding.sh BOARD SOURCE_DIR DATA_DIR WORKDIR HOST_TLM_PROGRAM
set -euo pipefail
board="$1" src="$2" data="$3" work="$4" host_tlm="$5"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cmake --preset "$board" -S "$src" -B "$work" -DSTICKSLIP_TABLE_IMAGE="$data/demo.img" \
  -DSTICKSLIP_RUN_SCRIPT="$data/demo.run" >"$work.configure.log" 2>&1 || { cat "$work.configure.log"; exit 1; }
cmake --build "$work" --target stickslip-fw >"$work.build.log" 2>&1 || { tail -n 30 "$work.build.log"; exit 1; }
bash "$here/qemu_run.sh" --board "$board" --elf "$work/firmware/board/stickslip-fw.elf" --exit 0 \
  --expect "tables ok: machine fw-test-demo" --expect "RUN END cycles=365 " --tlm "$work/embedded.tlm"
"$host_tlm" "$data/demo.img" "$data/demo.run" | grep '^\(TLM\|OUT\|INC\) ' >"$work/host.tlm" || true
[ -s "$work/host.tlm" ] || { echo "FAIL: the host printed no telemetry"; exit 1; }
cmp "$work/embedded.tlm" "$work/host.tlm" && echo "PASS: the embedded build's telemetry is the host's"
