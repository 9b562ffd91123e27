#!/usr/bin/env bash
# The main job (tools/dev demo): generate the reference tables, run the
# paper's corner-stencil dig in the host simulation, write its log and
# pictures under the output folder, and print a short summary.
#   tools/demo.sh BUILD_DIR OUT_DIR
set -euo pipefail
build="$1"; out="$2"
bin="$build/bin"
ref="tools/reference"
machine="$ref/machines/excavator-20t.json"
mkdir -p "$out"

echo "== tables: paper-corner site + 20-t excavator"
"$bin/stickslip-tables" build --site "$ref/sites/paper-corner.json" --machine "$machine" \
  -o "$out/paper-corner.img"
"$bin/stickslip-tables" inspect "$out/paper-corner.img" --slices "$out/slices" --axis z --at-m -1.0,0.5 \
  > "$out/tables.txt"
"$bin/stickslip-tables" inspect "$out/paper-corner.img" --slices "$out/slices" --axis y --at-m 0 >/dev/null
echo "   (inspection and distance-map slices: $out/tables.txt, $out/slices/)"

echo "== corner-stencil dig"
"$bin/stickslip-sim" run --tables "$out/paper-corner.img" --scenario "$ref/scenarios/paper-corner.json" \
  --machine "$machine" --site "$ref/sites/paper-corner.json" --out "$out"

echo
echo "Open the pictures in a browser: $out/*.svg"
