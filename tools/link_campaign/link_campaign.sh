#!/usr/bin/env bash
# The operator link's campaigns on the simulated station, with the reference
# tables built once into OUT/tables:
#   loss-phases  N (1000) short corner runs, each a total outage at a random
#                station phase, jitter and time: the time to the link_timeout
#                safe state and the hold after it (exit 1 on any run outside
#                timeout + one period);
#   lossy        the three reference digs at 0, 1, 10 and 30 % frame loss (and
#                50, 70 % to show where timeouts begin), S (20) station seeds each.
#
#   tools/link_campaign/link_campaign.sh [--build DIR] [--out DIR] [--runs N] [--seeds S]
#                                        [--rates-percent LIST] [--seed N]
# Reports: OUT/loss-phases.{md,json}, OUT/lossy.{md,json}; OUT/runs.log the commit.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build/host-release"
out="$root/out/link"
runs=1000
seeds=20
rates="0,1,10,30,50,70"
seed=1

die() { echo "link_campaign.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$(cd "${2:?--build needs a directory}" && pwd)"; shift 2 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --seeds) seeds="${2:?--seeds needs a number}"; shift 2 ;;
    --rates-percent) rates="${2:?--rates-percent needs a list}"; shift 2 ;;
    --seed) seed="${2:?--seed needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option \"$1\" (see --help)" ;;
  esac
done
bin="$build/bin"
for tool in stickslip-tables stickslip-link-campaign; do
  [ -x "$bin/$tool" ] || die "$bin/$tool is missing: build it (tools/dev link-campaign does), or give --build"
done
ref="$root/tools/reference"
mkdir -p "$out/tables"
out="$(cd "$out" && pwd)"
for s in corner trench wave; do
  img="$out/tables/paper-$s.img"
  [ -s "$img" ] && continue
  echo "== tables: paper-$s"
  "$bin/stickslip-tables" build --site "$ref/sites/paper-$s.json" --machine "$ref/machines/excavator-20t.json" \
    -o "$img.tmp" > "$img.log" 2>&1 || { cat "$img.log" >&2; rm -f "$img.tmp"; die "the tables for paper-$s were not built"; }
  mv -f "$img.tmp" "$img"
done
echo "$(date -u +%FT%TZ) $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown) runs=$runs seeds=$seeds rates=$rates seed=$seed" >> "$out/runs.log"

status=0
echo "== loss-phases: $runs runs"
"$bin/stickslip-link-campaign" loss-phases --tables "$out/tables/paper-corner.img" \
  --scenario "$ref/scenarios/paper-corner.json" --runs "$runs" --seed "$seed" --out "$out" > /dev/null || status=1
echo "== lossy: rates $rates %, $seeds seeds"
"$bin/stickslip-link-campaign" lossy --reference "$ref" --tables-dir "$out/tables" --rates-percent "$rates" \
  --seeds "$seeds" --seed "$seed" --out "$out" > /dev/null || status=1
echo "reports: $out/loss-phases.md, $out/lossy.md"
exit "$status"
