#!/usr/bin/env bash
# Aggregates a campaign directory's dig lines into OUT/report.md,
# OUT/report.json and OUT/digs.csv (one row per dig).
#   tools/campaign/report.sh OUT PLANNED_DIGS BIN_DIR
# Exits 1 if any dig violated the stencil, brought a sticky link below k, or
# failed to run; stalls are reported, not failed (they cost production, not
# safety).
set -euo pipefail
out="$1"; planned="$2"; bin="$3"
header="$("$bin/stickslip-campaign" header)"
stencils=(corner trench wave)
tsv="$out/digs.tsv"
tmp="$out/.report.$$"
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT

# Complete lines only; a dig file without its end marker (killed, or the
# tool refused its input) is a failure with its error file's first line.
: > "$tmp/lines"; : > "$tmp/failed"
for s in "${stencils[@]}"; do
  [ -d "$out/digs/$s" ] || continue
  for f in "$out/digs/$s"/*.dig; do
    [ -e "$f" ] || continue
    if [ "$(tail -c 4 "$f" | od -An -c | tr -d ' ')" = '\tok\n' ]; then
      cat "$f" >> "$tmp/lines"
    else
      printf '%s\t%s\n' "${f#"$out/"}" "$(head -n 1 "$f.err" 2>/dev/null || true)" >> "$tmp/failed"
    fi
  done
done
{ echo "$header"; sort -t$'\t' -k1,1 -k2,2n "$tmp/lines"; } > "$tsv"
tr '\t' ',' < "$tsv" > "$out/digs.csv"

col() {  # column number of a name in the header
  echo "$header" | tr '\t' '\n' | grep -nx "$1" | cut -d: -f1
}
c_st=1 c_tf="$(col target_fraction)" c_viol="$(col stencil_violated)" c_inc="$(col incursion_below_k)"
c_stall="$(col stalled)" c_stop="$(col longest_stop_s)" c_min="$(col min_target_fraction)"
c_true="$(col sticky_min_true_m)" c_est="$(col sticky_min_estimate_m)" c_k="$(col k_m)" c_safe="$(col safe_state_cycles)"

# Nearest-rank percentiles of one column (values sorted numerically).
pcts() {  # stencil-or-all column -> "n min p5 p25 p50 p75 p95 max mean"
  awk -F'\t' -v s="$1" -v c="$2" 'NR > 1 && (s == "all" || $1 == s) { print $c }' "$tsv" | sort -g |
    awk '{ v[NR] = $1; sum += $1 }
         function p(q,  r) { r = int(q * NR + 0.999999); if (r < 1) r = 1; if (r > NR) r = NR; return v[r] }
         END { if (NR == 0) { print "0 0 0 0 0 0 0 0 0"; exit }
               printf "%d %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", NR, v[1], p(0.05), p(0.25), p(0.5), p(0.75),
                      p(0.95), v[NR], sum / NR }'
}
count() {  # stencil-or-all awk-condition -> number of digs
  awk -F'\t' -v s="$1" "NR > 1 && (s == \"all\" || \$1 == s) && ($2) { n++ } END { print n + 0 }" "$tsv"
}
minof() { awk -F'\t' -v c="$1" 'NR > 1 && (m == "" || $c < m) { m = $c } END { print (m == "" ? "nan" : m) }' "$tsv"; }
hist() {  # stencil -> 10 counts of the target fraction in [0,0.1) .. [0.9,1]
  awk -F'\t' -v s="$1" -v c="$c_tf" 'NR > 1 && (s == "all" || $1 == s) {
      b = int($c * 10); if (b > 9) b = 9; if (b < 0) b = 0; h[b]++ }
    END { for (b = 0; b < 10; b++) printf "%d%s", h[b] + 0, (b < 9 ? " " : "\n") }' "$tsv"
}

run=$(( $(wc -l < "$tsv") - 1 ))
failed=$(wc -l < "$tmp/failed")
viol=$(count all "\$$c_viol == 1")
inc=$(count all "\$$c_inc == 1")
stalls=$(count all "\$$c_stall == 1")
stall_target=$(count all "\$$c_tf < \$$c_min")
stall_stop=$(count all "\$$c_stop >= 5")
safe=$(count all "\$$c_safe > 0")
ks="$(awk -F'\t' -v c="$c_k" 'NR > 1 { print $c }' "$tsv" | sort -u | paste -sd' ')"
commits="$(grep -o 'commit [^ ]*' "$out/runs.log" 2>/dev/null | sort -u | sed 's/^commit //' | paste -sd',' || true)"
read -r _ stop_min _ _ stop_p50 _ stop_p95 stop_max _ < <(pcts all "$c_stop")

{
  echo "# Closed-loop campaign"
  echo
  echo "Digs run: $run of $planned planned; failed to run: $failed. Commit(s): ${commits:-unknown}. k used: ${ks:-n/a} m."
  echo
  echo "| stencil | digs | stencil violations | sticky link below k (exact) | stalls | ended in safe state |"
  echo "|---|---|---|---|---|---|"
  for s in "${stencils[@]}" all; do
    echo "| $s | $(count "$s" 1) | $(count "$s" "\$$c_viol == 1") | $(count "$s" "\$$c_inc == 1") | $(count "$s" "\$$c_stall == 1") | $(count "$s" "\$$c_safe > 0") |"
  done
  echo
  echo "Closest sticky link: $(minof "$c_true") m exact, $(minof "$c_est") m by the controller's estimate."
  echo "Stalls: $stalls ($stall_target removed less than the scenario's min_target_removed, $stall_stop had the bucket"
  echo "stopped >= 5 s while commanded to move). Longest stop per dig: median $stop_p50 s, p95 $stop_p95 s, max $stop_max s."
  echo
  echo "Fraction of the target removed:"
  echo
  echo "| stencil | n | min | p5 | p25 | p50 | p75 | p95 | max | mean |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for s in "${stencils[@]}" all; do echo "| $s | $(pcts "$s" "$c_tf" | tr ' ' '|' | sed 's/|/ | /g') |"; done
  echo
  echo "Histogram (digs per tenth of the target removed):"
  echo
  echo "| stencil | 0-10% | 10-20% | 20-30% | 30-40% | 40-50% | 50-60% | 60-70% | 70-80% | 80-90% | 90-100% |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  for s in "${stencils[@]}" all; do echo "| $s | $(hist "$s" | sed 's/ / | /g') |"; done
  if [ "$failed" -gt 0 ]; then
    echo; echo "Digs that failed to run:"; echo
    head -n 20 "$tmp/failed" | sed 's/^/    /'
  fi
} > "$out/report.md"

{
  printf '{\n  "digs_planned": %s,\n  "digs_run": %s,\n  "digs_failed": %s,\n' "$planned" "$run" "$failed"
  printf '  "commits": "%s",\n  "k_m": "%s",\n' "$commits" "$ks"
  printf '  "stencil_violations": %s,\n  "incursions_below_k": %s,\n  "ended_in_safe_state": %s,\n' "$viol" "$inc" "$safe"
  printf '  "stalls": {"total": %s, "below_min_target": %s, "stopped_5s": %s},\n' "$stalls" "$stall_target" "$stall_stop"
  printf '  "sticky_min_true_m": %s,\n  "sticky_min_estimate_m": %s,\n' "$(minof "$c_true")" "$(minof "$c_est")"
  printf '  "target_fraction": {\n'
  first=1
  for s in "${stencils[@]}" all; do
    read -r n mn p5 p25 p50 p75 p95 mx mean < <(pcts "$s" "$c_tf")
    [ "$first" -eq 1 ] || printf ',\n'; first=0
    printf '    "%s": {"n": %s, "min": %s, "p5": %s, "p25": %s, "p50": %s, "p75": %s, "p95": %s, "max": %s, "mean": %s, "histogram_tenths": [%s]}' \
      "$s" "$n" "$mn" "$p5" "$p25" "$p50" "$p75" "$p95" "$mx" "$mean" "$(hist "$s" | sed 's/ /, /g')"
  done
  printf '\n  }\n}\n'
} > "$out/report.json"

cat "$out/report.md"
[ "$viol" -eq 0 ] && [ "$inc" -eq 0 ] && [ "$failed" -eq 0 ]
