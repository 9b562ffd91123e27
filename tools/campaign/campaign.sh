#!/usr/bin/env bash
# The closed-loop campaign: seeded, noisy digs over the three reference
# stencils on all cores (GNU parallel), resumable, then a report.
#
#   tools/campaign/campaign.sh [--build DIR] [--out DIR] [--digs N] [--jobs J]
#                              [--shard I/N] [--sshloginfile FILE] [--tables DIR] [--commit REV]
#                              [--no-report]
#
# Dig i (0 <= i < N) is stencil i mod 3 (corner, trench, wave) with seed
# i div 3 + 1; its result is one line in OUT/digs/STENCIL/SEED.dig. A dig whose
# file holds a complete line is never run again, so a killed campaign resumes
# where it stopped, and shards (--shard I/N keeps the digs with i mod N = I)
# written into one OUT make the same files as one run. --sshloginfile hands
# the digs to GNU parallel's ssh engine: every host needs this checkout, built,
# at the same path (docs/reliability.md). The tables are built into
# OUT/tables once, unless --tables names a folder holding paper-STENCIL.img.
# OUT/runs.log records each run's commit: this checkout's HEAD, or --commit
# when the build comes from another source tree.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build/host-release"
out="$root/out/campaign"
digs=10000
jobs=""
shard="0/1"
sshloginfile=""
tables=""
commit=""
report=1

die() { echo "campaign.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$(cd "${2:?--build needs a directory}" && pwd)"; shift 2 ;;
    --out) out="${2:?--out needs a directory}"; shift 2 ;;
    --digs) digs="${2:?--digs needs a number}"; shift 2 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift 2 ;;
    --shard) shard="${2:?--shard needs I/N}"; shift 2 ;;
    --sshloginfile) sshloginfile="${2:?--sshloginfile needs a file}"; shift 2 ;;
    --tables) tables="${2:?--tables needs a directory}"; shift 2 ;;
    --commit) commit="${2:?--commit needs a revision}"; shift 2 ;;
    --no-report) report=0; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option \"$1\" (see --help)" ;;
  esac
done
[[ "$digs" =~ ^[0-9]+$ ]] && [ "$digs" -ge 1 ] && [ "$digs" -le 10000000 ] \
  || die "--digs: expected a whole number in [1, 10^7], found \"$digs\""
[ -z "$jobs" ] || { [[ "$jobs" =~ ^[0-9]+$ ]] && [ "$jobs" -ge 1 ] && [ "$jobs" -le 4096 ]; } \
  || die "--jobs: expected a whole number in [1, 4096], found \"$jobs\""
[[ "$shard" =~ ^([0-9]+)/([0-9]+)$ ]] && [ "${BASH_REMATCH[2]}" -ge 1 ] && [ "${BASH_REMATCH[1]}" -lt "${BASH_REMATCH[2]}" ] \
  || die "--shard: expected I/N with 0 <= I < N, found \"$shard\""
shard_index="${BASH_REMATCH[1]}"; shard_count="${BASH_REMATCH[2]}"
[ -z "$sshloginfile" ] || [ -f "$sshloginfile" ] || die "--sshloginfile: no such file \"$sshloginfile\""
command -v parallel >/dev/null || die "GNU parallel is missing: tools/dev deps installs it (tools/debian-packages.txt)"
bin="$build/bin"
for tool in stickslip-tables stickslip-campaign; do
  [ -x "$bin/$tool" ] || die "$bin/$tool is missing: build it (tools/dev campaign does), or give --build"
done

ref="$root/tools/reference"
machine="$ref/machines/excavator-20t.json"
stencils=(corner trench wave)
mkdir -p "$out/digs"
out="$(cd "$out" && pwd)"
[ -n "$tables" ] || tables="$out/tables"
mkdir -p "$tables"
tables="$(cd "$tables" && pwd)"

# The tables, once per campaign directory (every shard reads the same ones).
for s in "${stencils[@]}"; do
  img="$tables/paper-$s.img"
  [ -s "$img" ] && continue
  echo "== tables: paper-$s"
  tmp="$img.tmp.$(hostname).$$"
  "$bin/stickslip-tables" build --site "$ref/sites/paper-$s.json" --machine "$machine" -o "$tmp" > "$tmp.log" 2>&1 \
    || { cat "$tmp.log" >&2; rm -f "$tmp" "$tmp.log"; die "the tables for paper-$s were not built (above)"; }
  mv -f "$tmp" "$img"; rm -f "$tmp.log"
done

# Complete: ends in a tab, "ok" and a line break (the dig tool's last column).
done_line() { [ -s "$1" ] && [ "$(tail -c 4 "$1" | od -An -c | tr -d ' ')" = '\tok\n' ]; }
todo="$out/todo.$shard_index-of-$shard_count.$$"
trap 'rm -f "$todo"' EXIT
total=0 skipped=0
for ((i = shard_index; i < digs; i += shard_count)); do
  s="${stencils[i % 3]}"; seed=$((i / 3 + 1))
  total=$((total + 1))
  if done_line "$out/digs/$s/$seed.dig"; then skipped=$((skipped + 1)); continue; fi
  echo "$s $seed"
done > "$todo"
dirty=""
if [ -z "$commit" ]; then
  commit="$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  dirty="$(git -C "$root" status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo "-with-local-changes" || true)"
fi
commit="${commit//[[:space:]]/_}"
echo "$(date -u +%FT%TZ) shard $shard digs $digs: $((total - skipped)) to run, $skipped done; commit $commit$dirty" \
  | tee -a "$out/runs.log"

if [ -s "$todo" ]; then
  # One job per core of each host (over ssh: as counted there, or ncpus/ in
  # the login file) unless --jobs says otherwise.
  engine=(-j "${jobs:-100%}")
  [ -t 2 ] && engine+=(--bar)
  [ -z "$sshloginfile" ] || engine+=(--sshloginfile "$sshloginfile" --workdir "$root")
  # The line goes to the dig's own file (stdout via --results), so a dig run
  # on another host comes back the same way; a failed dig leaves SEED.dig.err.
  # The job log (appended) holds each dig's host and wall time.
  parallel "${engine[@]}" --colsep ' ' --halt never --joblog "+$out/joblog.$shard_index-of-$shard_count" \
    --results "$out/digs/{1}/{2}.dig" \
    "$bin/stickslip-campaign" dig --stencil {1} --seed {2} --tables "$tables/paper-{1}.img" \
      --scenario "$ref/scenarios/paper-{1}.json" --site "$ref/sites/paper-{1}.json" --machine "$machine" \
    < "$todo" > /dev/null || true
fi

[ "$report" -eq 0 ] && exit 0
"$root/tools/campaign/report.sh" "$out" "$digs" "$bin"
