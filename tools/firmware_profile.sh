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
#
# PROFILE_CALLS=NAME also prints, for the function whose symbol contains NAME
# (for example MotionContextclE, the filter's pose provider), how many times
# it was called and the instructions of each call with everything it calls:
# a shadow stack of the return addresses of the bl/blx the run executes
# closes each call where it returns to its caller.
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
  /^0x[0-9a-f]+:/ { a = substr($1, 3, 8); if (block == "") { block = a; size[block] = 0 }; size[block]++; next }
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

[ -n "${PROFILE_CALLS:-}" ] || exit 0
start=$(arm-none-eabi-nm "$work/fw.elf" | awk -v name="$PROFILE_CALLS" '$3 ~ name && ($2 == "T" || $2 == "t") {print $1; exit}')
[ -n "$start" ] || { echo "PROFILE_CALLS=$PROFILE_CALLS: no such function in $elf" >&2; exit 1; }
awk -v target="$start" '
  function hex(s,   i, v) { v = 0; s = tolower(s); for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1; return v }
  BEGIN { t = hex(target); t -= t % 2 }  # a Thumb symbol has bit 0 set
  /^IN:/ { block = ""; next }
  /^0x[0-9a-f]+:/ {
    a = hex(substr($1, 3, 8)); if (block == "") { block = a; size[block] = 0 }; size[block]++
    # The halfwords of the encoding, then the mnemonic: a bl/blx returns after itself.
    bytes = 0; for (i = 2; i <= NF && $i ~ /^[0-9a-f][0-9a-f][0-9a-f][0-9a-f]$/; i++) bytes += 2
    ret[block] = ($i == "bl" || $i == "blx") ? a + bytes : -1
    next
  }
  /^$/ { block = ""; next }
  /^Trace/ {
    split($4, f, "/"); pc = hex(f[2])
    if (depth > 0 && stack[depth] == pc) {
      depth--
      if (inside && depth < entry) { inside = 0; cost[++calls] = spent }
    }
    if (!inside && pc == t) { inside = 1; entry = depth; spent = 0 }
    if (inside) spent += size[pc]
    if (ret[pc] >= 0 && pc in ret) stack[++depth] = ret[pc]
  }
  END {
    if (calls == 0) { print "no completed call"; exit }
    for (i = 1; i <= calls; i++) for (j = i + 1; j <= calls; j++) if (cost[j] < cost[i]) { x = cost[i]; cost[i] = cost[j]; cost[j] = x }
    printf "%d calls, instructions per call with its callees: min %d, median %d, max %d\n", calls, cost[1], cost[int((calls + 1) / 2)], cost[calls]
  }' "$work/qemu.log" | sed "s/^/$PROFILE_CALLS: /"
