#!/usr/bin/env bash
# Sharding and resuming give the same dig lines as one uninterrupted run.
#   shard_test.sh CAMPAIGN_SH BUILD_DIR TABLES_DIR WORK_DIR
set -euo pipefail
campaign="$1"; build="$2"; tables="$3"; work="$4"
digs=4
rm -rf "$work"
mkdir -p "$work"
fail() { echo "shard_test: FAIL: $*" >&2; exit 1; }
run() { "$campaign" --build "$build" --tables "$tables" --digs "$digs" --jobs 2 "$@"; }

run --out "$work/one" > "$work/one.log"
# Shard 1 of 2 through the ssh engine, with ":" (this host) as the only login.
echo ":" > "$work/hosts"
run --out "$work/two" --shard 0/2 --no-report > "$work/two-0.log"
run --out "$work/two" --shard 1/2 --sshloginfile "$work/hosts" > "$work/two-1.log"
"$(dirname "$campaign")/report.sh" "$work/two" "$digs" "$build/bin" > /dev/null
cmp "$work/one/digs.tsv" "$work/two/digs.tsv" || fail "two shards differ from one run"
[ "$(($(wc -l < "$work/one/digs.tsv") - 1))" -eq "$digs" ] || fail "expected $digs digs in one run"

# Resume: one dig killed mid-write (no end mark), one never run; the rest stay.
head -c 20 "$work/one/digs/corner/1.dig" > "$work/cut" && mv "$work/cut" "$work/one/digs/corner/1.dig"
rm "$work/one/digs/trench/1.dig"
touch -d '2000-01-01' "$work/one/digs/wave/1.dig"
cp "$work/one/digs.tsv" "$work/before.tsv"
run --out "$work/one" > "$work/resume.log"
grep -q "digs $digs: 2 to run, $((digs - 2)) done" "$work/resume.log" || fail "resume did not skip the finished digs"
[ "$(stat -c %Y "$work/one/digs/wave/1.dig")" -lt 1000000000 ] || fail "a finished dig was run again"
cmp "$work/before.tsv" "$work/one/digs.tsv" || fail "the resumed run differs"
echo "shard_test: 2 shards = 1 run ($digs digs); resume redid exactly the 2 unfinished digs"
