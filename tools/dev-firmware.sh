#!/usr/bin/env bash
# tools/dev firmware: build the firmware for both boards (presets mps2-an385
# and mps2-an500, in build/<board>/), then write the footprint and cost
# report to out/firmware/report.md (tools/firmware_report.sh: sections,
# stack depth, no heap, no soft float on the M3, instructions per cycle at
# the paper's size measured in QEMU), and run the three reference digs on
# both boards against the simulator (tools/firmware_reference_digs.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="$(nproc 2>/dev/null || echo 2)"
say() { printf '\n== %s\n' "$*"; }

for board in mps2-an385 mps2-an500; do
  say "firmware for $board"
  cmake --preset "$board" >/dev/null
  cmake --build --preset "$board" -j"$jobs"
  echo "   build/$board/firmware/board/stickslip-fw.elf"
done

say "host tools for the report (release)"
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j"$jobs" --target stickslip-fw-testdata stickslip-tables stickslip-sim

say "footprint and cost report"
tools/firmware_report.sh "$root/build" "$root/build/host-release" "$root/out/firmware"
sed -n '/^| board | case/,/^$/p' out/firmware/report.md
grep -A1 '^Target' out/firmware/report.md || true

say "the three reference digs on both boards, bit-identical to the simulator"
tools/firmware_reference_digs.sh "$root/build" "$root/build/host-release" "$root/out/firmware/reference"

