#!/usr/bin/env bash
# tools/dev bench: release build, the benchmarks side by side with FCL on the
# paper's configuration (reference site and excavator), instruction counts of
# single cycles under callgrind, and out/bench/report.md (docs/performance.md
# explains every figure).
#
#   tools/dev bench [--synthetic] [Google Benchmark flags, e.g. --benchmark_min_time=2]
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
for a in "$@"; do
  case "$a" in
    --synthetic) scene=(--synthetic) ;;
    --benchmark_*) bench_flags+=("$a") ;;
    *) die "unknown option $a (expected --synthetic or --benchmark_... flags)" ;;
  esac
done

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
} >"$tmp/report.md"

# Publish whole: the report and its raw data appear together or not at all.
for f in report.md side-by-side.md benchmarks.json scene.img callgrind.clearance.out callgrind.nominal.out \
         callgrind.sticky.out callgrind.worst.out; do
  mv -f "$tmp/$f" "$out/$f"
done
say "wrote $out/report.md"
sed -n '/## Side by side/,/## Table generation/p' "$out/report.md" | head -n -1
sed -n '/## Instruction counts/,/## Where/p' "$out/report.md" | head -n -1
