#!/usr/bin/env bash
# End to end on loopback: OpenSees (openseespy) runs the 5-story base-isolated building with
# the isolation-story damper as an `adapter` element; `cargo xtask opensees-site` serves it
# (rild's 200 kN MR damper, lag-aware tracking law, CFB controller, servo actuator and
# compensator, fixtures/scenarios/base-isolated.ron); then rild's own run of the same case and
# the integrator checks, and compare.py prints the table and fails if the coupled run is off.
#
#   examples/opensees/run.sh [OUT]      (default target/rild/opensees-example)
#
# XTASK overrides how the rild commands run (default: the dev profile, which `cargo test`
# has already built; `cargo xtask` would build the release profile).
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-target/rild/opensees-example}
XTASK=${XTASK:-cargo run --quiet --package xtask --}
RECORD=kobe-jma-ns
SCALE=0.3
VISCOUS=400000   # N·s/m, the passive dashpot of the integrator check
mkdir -p "$OUT"
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')

echo "== ground motion of the served run ($RECORD × $SCALE at the loop step)"
$XTASK opensees-site --record "$RECORD" --write-ground "$OUT/ground.txt"

echo "== coupled: OpenSees + rild site on 127.0.0.1:$PORT"
$XTASK opensees-site --record "$RECORD" --controller cfb --rates newmark-average-acceleration --port "$PORT" --connect-timeout 120 \
    --step-timeout 30 --out "$OUT/site" > "$OUT/site.log" 2>&1 &
SITE=$!
# Stop the site if anything below fails (it is ours; by its pid only).
trap 'kill "$SITE" 2>/dev/null || true' EXIT
timeout 600 python3 examples/opensees/building.py --ground "$OUT/ground.txt" --device adapter \
    --port "$PORT" --out "$OUT/coupled" > "$OUT/coupled.log"
wait "$SITE"
trap - EXIT
cat "$OUT/site.log"

echo "== rild alone, same controller (zoh, the scenario's integrator, and newmark)"
for integrator in zoh newmark; do
    $XTASK rths base-isolated --record "$RECORD" --scale "$SCALE" --controller cfb \
        --set "integrator=\"$integrator\"" --out "$OUT/rild-$integrator" --no-figures --json > "$OUT/rild-$integrator.json"
done

echo "== integrator check on the structure alone with a linear dashpot ($VISCOUS N·s/m)"
python3 examples/opensees/building.py --ground "$OUT/ground.txt" --device "viscous:$VISCOUS" \
    --out "$OUT/viscous-opensees" > /dev/null
$XTASK response base-isolated-5story --record "$RECORD" --scale "$SCALE" --dt 0.0005 \
    --device "viscous:story=0:c=$VISCOUS" --method time --integrator zoh \
    --out "$OUT/viscous-rild" > /dev/null

echo "== comparison"
python3 examples/opensees/compare.py "$OUT"
