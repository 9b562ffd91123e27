#!/usr/bin/env bash
# Runs one firmware image in QEMU for a test and checks what it printed.
# Optionally reflashes the table and run-script slots of a COPY of the ELF
# first (objcopy --update-section: the slots have fixed addresses, so no
# relink), then runs
#   qemu-system-arm -M BOARD -nographic -semihosting-config enable=on,target=native -kernel ELF
# under a timeout. By default with -icount shift=0,sleep=off: virtual time
# is the instruction count, so periods are exact whatever the host's load,
# and idle time between cycles is skipped (fast, deterministic).
#
#   qemu_run.sh --board B --elf E [--tables T.img] [--script S.run] [--log FILE]
#               [--tlm FILE (TLM, OUT and INC lines)] [--exit N] [--expect TEXT]... [--reject TEXT]...
#               [--timeout SECONDS] [--realtime] [--qemu-arg ARG]...
set -euo pipefail

board="" elf="" tables="" script="" log="" tlm="" want_exit="" timeout_s=60 realtime=0
expects=() rejects=() qemu_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --board) board="$2"; shift 2 ;;
    --elf) elf="$2"; shift 2 ;;
    --tables) tables="$2"; shift 2 ;;
    --script) script="$2"; shift 2 ;;
    --log) log="$2"; shift 2 ;;
    --tlm) tlm="$2"; shift 2 ;;
    --exit) want_exit="$2"; shift 2 ;;
    --expect) expects+=("$2"); shift 2 ;;
    --reject) rejects+=("$2"); shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --realtime) realtime=1; shift ;;
    --qemu-arg) qemu_args+=("$2"); shift 2 ;;
    *) echo "qemu_run.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$board" ] && [ -f "$elf" ] || { echo "qemu_run.sh: need --board and an existing --elf (got '$elf')" >&2; exit 2; }
command -v qemu-system-arm >/dev/null || { echo "FAIL: qemu-system-arm not found (tools/dev installs it)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
image="$work/fw.elf"
patch=()
[ -n "$tables" ] && patch+=(--update-section ".table_image=$tables")
[ -n "$script" ] && patch+=(--update-section ".run_script=$script")
if [ "${#patch[@]}" -gt 0 ]; then
  arm-none-eabi-objcopy "${patch[@]}" "$elf" "$image"
else
  cp "$elf" "$image"
fi

qemu=(qemu-system-arm -M "$board" -nographic -semihosting-config enable=on,target=native -kernel "$image")
[ "$realtime" -eq 1 ] || qemu+=(-icount shift=0,sleep=off)
[ "${#qemu_args[@]}" -eq 0 ] || qemu+=("${qemu_args[@]}")

out="$work/uart.log"
set +e
timeout "$timeout_s" "${qemu[@]}" </dev/null >"$out" 2>"$work/qemu.err"
rc=$?
set -e
tr -d '\r' <"$out" >"$out.clean" && mv "$out.clean" "$out"
[ -n "$log" ] && cp "$out" "$log"
# The telemetry stream: TLM lines with the warning output's and the incursion log's (OUT, INC).
[ -n "$tlm" ] && { grep '^\(TLM\|OUT\|INC\) ' "$out" >"$tlm" || true; }

fail=0
report() { echo "FAIL: $*"; fail=1; }
if [ "$rc" -eq 124 ]; then report "timed out after ${timeout_s}s"; fi
if [ -n "$want_exit" ] && [ "$rc" != "$want_exit" ]; then report "exit code $rc, expected $want_exit"; fi
for e in "${expects[@]}"; do grep -qF -- "$e" "$out" || report "UART output lacks: $e"; done
for r in "${rejects[@]}"; do ! grep -qF -- "$r" "$out" || report "UART output has: $r"; done
echo "== $board $(basename "$elf") ${tables:+tables=$(basename "$tables")} ${script:+script=$(basename "$script")}: exit $rc, $(grep -c '^TLM ' "$out" || true) TLM lines"
grep -v '^TLM \|^CST ' "$out" | head -n 60
[ -s "$work/qemu.err" ] && { echo "-- qemu stderr:"; head -n 20 "$work/qemu.err"; }
[ "$fail" -eq 0 ] && echo "PASS"
exit "$fail"
