#!/usr/bin/env bash
# The map-generation benchmark (a report, not a timed test):
#   - the paper's site, 20 x 20 x 14 m at 15 cm (1.7e6 voxels): <= 1 s, EDT alone reported;
#   - the same site at 5 cm (4.5e7 voxels): completes in < 2 GB.
# Each case runs in its own process so its peak RSS is its own.
#   tools/tables_cli/bench_sites.sh BUILD_DIR OUT_DIR
# Writes OUT_DIR/site-map-bench.jsonl (one `bench-site --json` object per
# case, plus "target" and "met") and OUT_DIR/site-map-bench.md, and prints
# the latter. Format: docs/table-tools.md, "Benchmark report".
set -euo pipefail
build="$1"; out="$2"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tables="$build/bin/stickslip-tables"
[ -x "$tables" ] || { echo "bench_sites.sh: $tables not found (build the host-release preset first)" >&2; exit 1; }
site="$root/tools/reference/sites/paper-corner.json"
mkdir -p "$out"
jsonl="$out/site-map-bench.jsonl"; md="$out/site-map-bench.md"
: > "$jsonl"

field() { sed -n "s/.*\"$2\":\([^,}]*\).*/\1/p" <<<"$1" | tr -d '"'; }

{
  echo "| case | voxels | threads | total (s) | EDT (s) | rasterise (s) | refine (s) | worst slack (m) | peak RSS (MB) | target | met |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
} > "$md"
for spec in "paper-15cm 0.15 time" "paper-5cm 0.05 memory"; do
  read -r label voxel kind <<<"$spec"
  line="$("$tables" bench-site --site "$site" --voxel "$voxel" --json --quiet --label "$label")"
  total="$(field "$line" total_s)"; rss="$(field "$line" peak_rss_bytes)"
  if [ "$kind" = time ]; then
    target="total <= 1 s"; met="$(awk -v t="$total" 'BEGIN { print (t <= 1.0) ? "true" : "false" }')"
  else
    target="peak RSS < 2 GB"; met="$(awk -v r="$rss" 'BEGIN { print (r < 2e9) ? "true" : "false" }')"
  fi
  echo "${line%\}},\"target\":\"$target\",\"met\":$met}" >> "$jsonl"
  awk -v c="$label" -v v="$(field "$line" voxels)" -v th="$(field "$line" threads)" -v t="$total" \
      -v e="$(field "$line" edt_s)" -v ra="$(field "$line" raster_s)" -v re="$(field "$line" refine_s)" \
      -v s="$(field "$line" worst_slack_m)" -v m="$rss" -v tg="$target" -v ok="$met" \
      'BEGIN { printf "| %s | %d | %d | %.3f | %.3f | %.3f | %.3f | %.4f | %.0f | %s | %s |\n", c, v, th, t, e, ra, re, s, m / 1e6, tg, (ok == "true" ? "yes" : "NO") }' >> "$md"
done
cat "$md"
