#!/usr/bin/env bash
# Drive it yourself (tools/dev station): the paper's corner site, the live
# simulator and the operator station, then the page in a browser (or its URL
# when there is no display). The corner dig is recorded once for the replay.
#   tools/station/drive.sh BUILD_DIR OUT_DIR
# Ports: STICKSLIP_SIM_PORT (47000), STICKSLIP_TELEMETRY_PORT (47001), STICKSLIP_HTTP_PORT (47080).
set -euo pipefail
build="$1"; out="$2"
bin="$build/bin"
ref="tools/reference"
machine="$ref/machines/excavator-20t.json"
site="$ref/sites/paper-corner.json"
scenario="$ref/scenarios/paper-corner.json"
image="$out/paper-corner.img"
sim_port="${STICKSLIP_SIM_PORT:-47000}"
telemetry_port="${STICKSLIP_TELEMETRY_PORT:-47001}"
http_port="${STICKSLIP_HTTP_PORT:-47080}"
mkdir -p "$out"

if [ ! -f "$image" ] || [ "$site" -nt "$image" ] || [ "$machine" -nt "$image" ]; then
  echo "== tables: paper-corner site + 20-t excavator (once)"
  "$bin/stickslip-tables" build --site "$site" --machine "$machine" -o "$image"
fi
if [ ! -f "$out/corner-run/log.csv" ] || [ "$image" -nt "$out/corner-run/log.csv" ]; then
  echo "== the corner dig, recorded for the replay (once)"
  "$bin/stickslip-sim" run --tables "$image" --scenario "$scenario" --machine "$machine" --out "$out/corner-run" --quiet
fi

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT INT TERM

echo "== live simulator on UDP 127.0.0.1:$sim_port for an hour (the log is written to $out/live/ when it ends)"
"$bin/stickslip-sim" run --live --port "$sim_port" --telemetry-port "$telemetry_port" --duration-s 3600 \
  --tables "$image" --machine "$machine" --scenario "$scenario" --site "$site" --out "$out/live" --quiet &
pids+=($!)
echo "== operator station"
"$bin/stickslip-station" --tables "$image" --udp "127.0.0.1:$sim_port" --telemetry-port "$telemetry_port" \
  --http-port "$http_port" --site "$site" --replay "$out/corner-run/log.csv" &
pids+=($!)

url="http://127.0.0.1:$http_port/"
sleep 1
if { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; } && command -v xdg-open >/dev/null; then
  xdg-open "$url" >/dev/null 2>&1 || true
  echo "== the page is open: $url"
else
  echo "== no display: open $url in a browser on this machine"
fi
echo "   Enter acknowledges (once, at neutral); hold Space (dead-man) and drive with W/S A/D Up/Down Q/E."
echo "   Ctrl-C stops both."
wait -n "${pids[@]}"
