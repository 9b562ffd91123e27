#!/usr/bin/env bash
# Where the firmware's instructions go, per function, in QEMU: a profile of
# one run (for example the worst case of the cost report), without any
# instrumentation in the firmware.
#
#   tools/firmware_profile.sh BOARD FW.elf TABLES.img RUN.bin [CYCLES]
#
# QEMU logs every translated block with its instructions (-d in_asm) and
# every block it executes (-d exec, with chaining off so that none is
# skipped); the two give instructions executed per function. The boot-time
# CRC of the table image is filtered out (-dfilter) so the cycle dominates.
# CYCLES (default 20) shortens the run script to keep the log small (about
# 20 MB a cycle at the paper's size). Prints the top functions (PROFILE_TOP,
# default 15) with their share and instructions per cycle.
set -euo pipefail
board="$1" elf="$2" tables="$3" script="$4" cycles="${5:-20}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The script with its cycle count (u32 LE at offset 8) cut to CYCLES.
cp "$script" "$work/run.bin"
printf "$(printf '\\x%02x\\x%02x\\x%02x\\x%02x' $((cycles & 255)) $(((cycles >> 8) & 255)) \
  $(((cycles >> 16) & 255)) $(((cycles >> 24) & 255)))" |
  dd of="$work/run.bin" bs=1 seek=8 count=4 conv=notrunc status=none
arm-none-eabi-objcopy --update-section ".table_image=$tables" --update-section ".run_script=$work/run.bin" \
  "$elf" "$work/fw.elf"

read -r crc_start crc_size < <(arm-none-eabi-nm -S "$work/fw.elf" | awk '$4 == "_ZN4core5image15ComputeImageCrcEPKhj" {print $1, $2}')
filter="0x0..$(printf '0x%x' $((16#$crc_start - 1))),$(printf '0x%x' $((16#$crc_start + 16#$crc_size)))..0x1bffff"

qemu-system-arm -M "$board" -nographic -semihosting-config enable=on,target=native -icount shift=0,sleep=off \
  -kernel "$work/fw.elf" -d in_asm,nochain,exec -dfilter "$filter" -D "$work/qemu.log" </dev/null >"$work/uart.log"
ran=$(grep -c '^TLM ' "$work/uart.log" || true)

# In an "IN:" block, count its instruction lines under the block's first
# address; on each "Trace" line add that block's count to its symbol.
awk -v cycles="$ran" '
  /^IN:/ { block = ""; next }
  /^0x[0-9a-f]+:/ { a = substr($1, 3, 8); if (block == "") block = a; size[block]++; next }
  /^$/ { block = ""; next }
  /^Trace/ {
    split($4, f, "/"); pc = f[2]; sym = $NF
    if (sym ~ /^\[/) sym = "0x" pc
    total[sym] += size[pc]; all += size[pc]
  }
  END {
    for (s in total) printf "%d %s\n", total[s], s
    printf "%d TOTAL\n", all
  }' "$work/qemu.log" | sort -rn >"$work/profile.txt"

all=$(awk '$2 == "TOTAL" {print $1}' "$work/profile.txt")
echo "$board: $ran cycles; $all instructions outside the boot CRC ($(( all / (ran > 0 ? ran : 1) )) per cycle)"
grep -v ' TOTAL$' "$work/profile.txt" | sed -n "1,${PROFILE_TOP:-15}p" | while read -r n sym; do
  printf '%12d  %5s%%  %10d/cycle  %s\n' "$n" "$(awk -v n="$n" -v a="$all" 'BEGIN {printf "%.1f", 100 * n / a}')" \
    "$(( n / (ran > 0 ? ran : 1) ))" "$(echo "$sym" | arm-none-eabi-c++filt | cut -c1-90)"
done
