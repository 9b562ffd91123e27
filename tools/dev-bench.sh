#!/usr/bin/env bash
# tools/dev bench: release build, the benchmarks side by side with FCL on the
# paper's configuration (reference site and excavator), instruction counts of
# single cycles under callgrind, and out/bench/report.md (docs/performance.md
# explains every figure).
#
#   tools/dev bench [--synthetic] [--baseline REV] [Google Benchmark flags, e.g. --benchmark_min_time=2]
#
# --baseline REV (a commit of this repository, e.g. cdf0dc6): also builds that
# commit's own stickslip-bench (out/bench/baseline-REV/, kept for the next
# run) and times both worst-case slippery cycles in turn, in this one run, each
# on its own commit's reference scene: on a shared, noisy machine only a ratio
# measured side by side means anything.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="$(nproc 2>/dev/null || echo 2)"
out="$root/out/bench"
bin="$root/build/host-release/bin"
site="tools/reference/sites/paper-corner.json"
machine="tools/reference/machines/excavator-20t.json"

say() { printf '\n== %s\n' "$*"; }
die() { printf 'dev-bench: %s\n' "$*" >&2; exit 1; }

scene=(--site "$site" --machine "$machine")
bench_flags=()
baseline=""
while [ $# -gt 0 ]; do
  case "$1" in
    --synthetic) scene=(--synthetic) ;;
    --baseline)
      [ $# -ge 2 ] || die "--baseline needs a commit (for example --baseline cdf0dc6)"
      baseline="$2"
      shift
      ;;
    --benchmark_*) bench_flags+=("$1") ;;
    *) die "unknown option $1 (expected --synthetic, --baseline REV or --benchmark_... flags)" ;;
  esac
  shift
done
if [ -n "$baseline" ]; then
  baseline_rev="$(git rev-parse --verify --quiet "$baseline^{commit}")" ||
    die "--baseline $baseline: no such commit in this repository"
  baseline_rev="${baseline_rev:0:12}"
fi

say "release build"
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j"$jobs" --target stickslip-bench stickslip-bench-cycle
[ -x "$bin/stickslip-bench" ] || die "stickslip-bench was not built: are libbenchmark-dev and libfcl-dev installed? (tools/dev deps)"
command -v valgrind >/dev/null || die "valgrind is missing (tools/dev deps installs it)"

mkdir -p "$out"
tmp="$(mktemp -d "$out/.run.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

say "benchmarks: ours and FCL on the same scene"
"$bin/stickslip-bench" "${scene[@]}" --report "$tmp/side-by-side.md" --write-image "$tmp/scene.img" \
  --benchmark_out="$tmp/benchmarks.json" --benchmark_out_format=json "${bench_flags[@]}"

say "instruction counts: one step each under callgrind"
declare -A ir facts
for c in clearance nominal sticky worst; do
  valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no \
    --callgrind-out-file="$tmp/callgrind.$c.out" \
    "$bin/stickslip-bench-cycle" --image "$tmp/scene.img" --case "$c" >"$tmp/cycle.$c.txt" 2>"$tmp/valgrind.$c.log" ||
    { cat "$tmp/valgrind.$c.log" >&2; die "the callgrind run of case $c failed"; }
  ir[$c]="$(awk '/^totals:/ {print $2}' "$tmp/callgrind.$c.out")"
  facts[$c]="$(grep '^case=' "$tmp/cycle.$c.txt")"
  [ -n "${ir[$c]}" ] && [ "${ir[$c]}" -gt 0 ] || die "no instructions collected for case $c (see $tmp/valgrind.$c.log)"
  printf '%-9s %10s instructions   %s\n' "$c" "${ir[$c]}" "${facts[$c]}"
  callgrind_annotate --inclusive=yes "$tmp/callgrind.$c.out" 2>/dev/null | sed -n '/^Ir/,$p' | head -25 \
    >"$tmp/profile.$c.txt" || true
done

fact() {  # case key
  tr ' ' '\n' <<<"${facts[$1]}" | awk -F= -v k="$2" '$1 == k {print $2}'
}

commit="$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
git diff --quiet HEAD -- 2>/dev/null || commit="$commit (with uncommitted changes)"
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
[ -n "$cpu" ] || cpu="unknown"

# The worst-case slippery cycle of this tree and of the baseline, timed in
# turn (rounds x repetitions each), each binary on its own commit's scene.
if [ -n "$baseline" ]; then
  base_dir="$out/baseline-$baseline_rev"
  if [ ! -x "$base_dir/build/bin/stickslip-bench" ]; then
    say "baseline $baseline_rev: its own release build of stickslip-bench ($base_dir)"
    rm -rf "$base_dir"
    mkdir -p "$base_dir/src"
    git archive "$baseline_rev" | tar -x -C "$base_dir/src"
    cmake -S "$base_dir/src" -B "$base_dir/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$base_dir/build" -j"$jobs" --target stickslip-bench
  fi
  say "side by side: the worst-case slippery cycle here and at $baseline_rev, in turn"
  rounds=5
  for r in $(seq 1 "$rounds"); do
    for who in here base; do
      src="$root"
      b="$bin/stickslip-bench"
      if [ "$who" = base ]; then
        src="$base_dir/src"
        b="$base_dir/build/bin/stickslip-bench"
      fi
      (cd "$src" && "$b" --site "$site" --machine "$machine" --benchmark_filter='^ours/cycle_worst_case_slippery$' \
        --benchmark_repetitions=5 --benchmark_out="$tmp/side.$who.$r.json" --benchmark_out_format=json >/dev/null) ||
        die "the $who run of the side-by-side timing failed"
    done
  done
  python3 - "$tmp" "$rounds" "$baseline_rev" "$commit" >"$tmp/baseline.md" <<'PY'
import json, statistics, sys
tmp, rounds, base, here = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
def times(who, key):
    out = []
    for r in range(1, rounds + 1):
        with open(f"{tmp}/side.{who}.{r}.json") as f:
            for b in json.load(f)["benchmarks"]:
                if b.get("run_type") == "iteration":
                    out.append(b[key] * {"us": 1.0, "ns": 1e-3, "ms": 1e3}[b["time_unit"]])
    return out
rows = {who: (times(who, "cpu_time"), times(who, "real_time")) for who in ("here", "base")}
print("## Side by side with a baseline commit\n")
print(f"The worst-case slippery cycle (`ours/cycle_worst_case_slippery`), {rounds} rounds in turn, "
      f"{len(rows['here'][0]) // rounds} repetitions each, each commit's binary on its own reference scene (µs):\n")
print("| commit | CPU time: median | min | max | wall clock: median |")
print("|---|---|---|---|---|")
for who, name in (("here", f"{here} (this tree)"), ("base", f"{base} (baseline)")):
    cpu, real = rows[who]
    print(f"| {name} | {statistics.median(cpu):.2f} | {min(cpu):.2f} | {max(cpu):.2f} | {statistics.median(real):.2f} |")
ratio = statistics.median(rows["here"][0]) / statistics.median(rows["base"][0])
fastest = min(rows["here"][0]) / min(rows["base"][0])
print(f"\nThis tree's worst case takes **{ratio:.2f}×** the baseline's CPU time (medians; {fastest:.2f}× between the "
      "fastest repetitions, which a busy machine disturbs least; the target is within 1.20×).")
PY
  cat "$tmp/baseline.md"
fi

{
  echo "# Stickslip benchmarks against FCL"
  echo
  echo "- commit: \`$commit\`"
  echo "- CPU: $cpu ($(nproc) logical CPUs), $(uname -sr)"
  echo "- compiler: $(${CXX:-c++} --version | head -1); build: host-release (CMAKE_BUILD_TYPE=Release)"
  echo "- FCL $(dpkg-query -W -f='${Version}' libfcl-dev 2>/dev/null || echo '?'), Google Benchmark $(dpkg-query -W -f='${Version}' libbenchmark-dev 2>/dev/null || echo '?'), $(valgrind --version)"
  echo "- date: $(date -u +%Y-%m-%dT%H:%MZ); load average when done: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "- how to read this: docs/performance.md"
  echo
  cat "$tmp/side-by-side.md"
  echo
  echo "## Instruction counts (callgrind, exactly one call after setup and a warm-up)"
  echo
  echo "| call | outcome | instructions | spheres × checks | per sphere per check | voxel reads | per voxel read |"
  echo "|---|---|---|---|---|---|---|"
  for c in clearance nominal sticky worst; do
    s="$(fact "$c" spheres)"; k="$(fact "$c" checks)"; v="$(fact "$c" voxel_reads)"
    o="$(fact "$c" outcome)"; [ -n "$o" ] || o="(EvaluateClearance only)"
    awk -v c="$c" -v o="$o" -v ir="${ir[$c]}" -v s="$s" -v k="$k" -v v="$v" 'BEGIN {
      printf "| %s | %s | %d | %d × %d | %.1f | %d | %.1f |\n", c, o, ir, s, k, ir / (s * k), v, ir / v }'
  done
  echo
  echo "A check is one pass over every sphere of the model, as the cycle's telemetry counts them (clearance_passes):"
  echo "the monitor at X_m, the filter's X_m (when not reused) and candidate, and one re-check per slide candidate"
  echo "tried (Λ, the tangent slide, the step out; docs/slides.md). The cycle's figure also carries its forward and"
  echo "inverse kinematics, Λ and the surface normals over the bucket's spheres in contact ($(fact worst contact_spheres) of $(fact worst bucket_spheres) in the worst case)"
  echo "and the telemetry record."
  echo
  worst_per="$(awk -v ir="${ir[worst]}" -v s="$(fact worst spheres)" -v k="$(fact worst checks)" 'BEGIN {printf "%.1f", ir / (s * k)}')"
  clear_per="$(awk -v ir="${ir[clearance]}" -v s="$(fact clearance spheres)" 'BEGIN {printf "%.1f", ir / s}')"
  met() { awk -v x="$1" 'BEGIN {print (x <= 60 ? "yes" : "no")}'; }
  echo "| target | measured | met |"
  echo "|---|---|---|"
  echo "| ≤ 60 host instructions per sphere per check, worst-case cycle | $worst_per | $(met "$worst_per") |"
  echo "| ≤ 60 host instructions per sphere per check, the clearance pass alone | $clear_per | $(met "$clear_per") |"
  echo
  echo "## Where the worst-case cycle's instructions go (callgrind_annotate, inclusive)"
  echo
  echo '```'
  cat "$tmp/profile.worst.txt"
  echo '```'
  if [ -f "$tmp/baseline.md" ]; then
    echo
    cat "$tmp/baseline.md"
  fi
} >"$tmp/report.md"

# Publish whole: the report and its raw data appear together or not at all.
for f in report.md side-by-side.md benchmarks.json scene.img callgrind.clearance.out callgrind.nominal.out \
         callgrind.sticky.out callgrind.worst.out; do
  mv -f "$tmp/$f" "$out/$f"
done
say "wrote $out/report.md"
sed -n '/## Side by side/,/## Table generation/p' "$out/report.md" | head -n -1
sed -n '/## Instruction counts/,/## Where/p' "$out/report.md" | head -n -1
