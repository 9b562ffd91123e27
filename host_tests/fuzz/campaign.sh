#!/usr/bin/env bash
# The long fuzzing campaigns (tools/dev fuzz): each harness of the build's
# fuzzers.txt, one after the other, for SECONDS each (or until RUNS
# executions), with its corpus kept in OUT/NAME/corpus so the next campaign
# resumes from it. Prints and appends to OUT/summary.tsv: executions, time,
# crashes (crash-, leak-, timeout-, oom- files), corpus size, commit.
#
#   campaign.sh BUILD OUT [NAME|all] [SECONDS] [RUNS]
set -euo pipefail
build="$1" out="$2" which="${3:-all}" seconds="${4:-60}" runs="${5:--1}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
manifest="$build/host_tests/fuzz/fuzzers.txt"
[ -f "$manifest" ] || { echo "no $manifest: build the host-clang preset first" >&2; exit 2; }
commit="$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$here" status --porcelain 2>/dev/null | grep -qv '^??' && echo '+dirty' || true)"
mkdir -p "$out"
[ -f "$out/summary.tsv" ] || printf 'date\tcommit\tharness\texecutions\tseconds\tcrashes\tcorpus\n' >"$out/summary.tsv"

found=0 failed=0
printf '%-12s %14s %9s %8s %8s\n' harness executions seconds crashes corpus
while read -r name binary max_len seeds; do
  case "$name" in ''|'#'*) continue ;; esac
  [ "$which" = all ] || [ "$which" = "$name" ] || continue
  found=1
  dir="$out/$name"
  mkdir -p "$dir"
  before="$(find "$dir" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'leak-*' -o -maxdepth 1 -name 'timeout-*' \
            -o -maxdepth 1 -name 'oom-*' | wc -l)"
  start="$(date +%s)"
  # shellcheck disable=SC2086  # seeds: one folder a word
  bash "$here/run_fuzzer.sh" "$binary" "$dir" "$max_len" $seeds -- -max_total_time="$seconds" -runs="$runs" \
    >"$dir/log.txt" 2>&1 || true
  elapsed=$(( $(date +%s) - start ))
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log.txt" | tail -n 1)"
  after="$(find "$dir" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'leak-*' -o -maxdepth 1 -name 'timeout-*' \
           -o -maxdepth 1 -name 'oom-*' | wc -l)"
  crashes=$(( after - before ))
  # A run that died before its final stats (a crash) still counts its executions.
  [ -n "$execs" ] || execs="$(grep -oE '^#[0-9]+' "$dir/log.txt" | tail -n 1 | tr -d '#')"
  corpus="$(find "$dir/corpus" -type f | wc -l)"
  printf '%-12s %14s %9s %8s %8s\n' "$name" "${execs:-0}" "$elapsed" "$crashes" "$corpus"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$commit$dirty" "$name" "${execs:-0}" "$elapsed" \
    "$crashes" "$corpus" >>"$out/summary.tsv"
  if [ "$crashes" -gt 0 ]; then
    failed=1
    echo "  $name: crashing inputs in $dir (log: $dir/log.txt)"
  fi
done <"$manifest"
[ "$found" = 1 ] || { echo "no harness named '$which' in $manifest" >&2; exit 2; }
exit "$failed"
