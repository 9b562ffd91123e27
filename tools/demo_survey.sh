#!/usr/bin/env bash
# The reference survey site dug in the demo's style: tables from survey data
# (a GeoTIFF DEM in UTM coordinates, the paper's trench as a LandXML design
# surface, STL structures, a LAS scan, pipes as CSV), then the paper's trench
# strategy on the design surface in the host simulation.
#   tools/demo_survey.sh BUILD_DIR OUT_DIR
set -euo pipefail
build="$1"; out="$2"
bin="$build/bin"
ref="tools/reference"
machine="$ref/machines/excavator-20t.json"
site="$ref/sites/survey/site.json"
mkdir -p "$out"

echo "== tables: survey site + 20-t excavator"
"$bin/stickslip-tables" build --site "$site" --machine "$machine" -o "$out/survey.img"

echo "== design-surface dig"
"$bin/stickslip-sim" run --tables "$out/survey.img" --scenario "$ref/scenarios/survey-trench.json" \
  --machine "$machine" --site "$site" --out "$out"

echo
echo "Open the pictures in a browser: $out/*.svg"
