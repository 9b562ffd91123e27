#!/usr/bin/env bash
# An injected sensor fault on a board: the board and the simulator run the
# same scenario (its plant fault travels in the run script's bytes 57..63),
# their telemetry must be bit-identical (compare_with_sim.sh), and it must
# latch sensor_fault (telemetry byte 116 = 2) no earlier than FROM_CYCLE and
# within WITHIN cycles of it.
#
#   check_sensor_fault.sh FROM_CYCLE WITHIN -- COMPARE_WITH_SIM_ARGS...
set -euo pipefail
from="$1" within="$2"; shift 2
[ "${1:-}" = "--" ] && shift
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="${7:?WORKDIR}"
bash "$here/compare_with_sim.sh" "$@"
# "TLM " then 2 hex digits per byte: byte 116 starts at character 4 + 232 + 1.
grep '^TLM ' "$work/sim.tlm" >"$work/sim.tlm-only"  # without the OUT and INC lines: a line per cycle
first=$(awk '{ if (substr($0, 237, 2) != "00") { print NR - 1; exit } }' "$work/sim.tlm-only")
if [ -z "$first" ]; then echo "FAIL: no fault latched"; exit 1; fi
code=$(sed -n "$((first + 1))p" "$work/sim.tlm-only" | cut -c237-238)
echo "first fault at cycle $first, code $code"
[ "$code" = "02" ] || { echo "FAIL: expected sensor_fault (02)"; exit 1; }
[ "$first" -ge "$from" ] || { echo "FAIL: latched before the fault was injected (cycle $from)"; exit 1; }
[ "$first" -le $((from + within)) ] || { echo "FAIL: latched more than $within cycles after cycle $from"; exit 1; }
echo "PASS: sensor_fault latched $((first - from)) cycles after the injection, bit-identical on the board"
