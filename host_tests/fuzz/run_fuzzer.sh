#!/usr/bin/env bash
# One bounded libFuzzer run, for CTest (label fuzz) and tools/dev fuzz:
#
#   run_fuzzer.sh FUZZER WORKDIR MAX_LEN SEED_DIR... -- LIBFUZZER_FLAGS...
#
# libFuzzer writes the inputs it finds into its first corpus folder, so that
# is WORKDIR/corpus, never a source folder; crashing inputs go to
# WORKDIR/crash-* (the path is printed). The seed folders are only read.
set -euo pipefail
fuzzer="$1" work="$2" max_len="$3"
shift 3
seeds=()
while [ "$#" -gt 0 ] && [ "$1" != "--" ]; do
  [ -d "$1" ] && seeds+=("$1")
  shift
done
[ "${1:-}" = "--" ] && shift
mkdir -p "$work/corpus"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
# -timeout: one slow input is a finding (a hang); -malloc_limit_mb: so is
# one allocation beyond any sane file's need. -use_value_profile helps the
# fuzzer through the parsers' magic numbers and range checks.
exec "$fuzzer" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -use_value_profile=1 \
  -print_final_stats=1 -artifact_prefix="$work/" "$@" "$work/corpus" "${seeds[@]}"
