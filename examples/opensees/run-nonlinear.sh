#!/usr/bin/env bash
# Nonlinear stories in OpenSees and in rild, alone (docs/models.md I, docs/opensees.md): the
# yielding SDOF (fixtures/structures/bilinear-sdof.ron) and the nonlinear 5-story base-isolated
# building (base-isolated-5story-nonlinear.ron), each under Kobe with a linear dashpot across its
# first story, OpenSees (Steel01, Newton) against rild's Newmark–Newton step
# (cargo xtask response --method time --integrator newmark). Writes, per structure S,
# OUT/S/opensees-alone/opensees.json and OUT/S/rild-alone.json with peak_story_drift_m and
# residual_story_drift_m (base up), and exits non-zero when they differ by more than the
# tolerance nonlinear_compare.py derives. Then the nonlinear building coupled: OpenSees (Steel01
# stories, Newton) with rild's site serving the MR damper under CFB across the isolation story
# (cargo xtask opensees-site), against rild's own RTHS of the same building
# (nonlinear_coupled_compare.py states the criterion); OUT/coupled/.
#
#   examples/opensees/run-nonlinear.sh [OUT]      (default target/rild/opensees-nonlinear)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-target/rild/opensees-nonlinear}
XTASK=${XTASK:-cargo run --quiet --package xtask --}
RECORD=fixtures/ground-motions/kobe-jma-ns.txt
DT=0.005
mkdir -p "$OUT"
status=0
for case in "bilinear-sdof 1 1.0 50000" "base-isolated-5story-nonlinear 6 1.0 400000"; do
    read -r name stories scale viscous <<< "$case"
    dir="$OUT/$name"
    echo "== $name: Kobe x $scale at $DT s, dashpot $viscous N·s/m across story 0"
    python3 examples/opensees/nonlinear.py write-grounds "$RECORD" "$scale" "$DT" "$dir"
    python3 examples/opensees/nonlinear.py opensees "fixtures/structures/$name.ron" "$dir/ground-opensees.txt" "$DT" \
        "$viscous" "$dir/opensees-alone/opensees.json" > /dev/null
    $XTASK response "fixtures/structures/$name.ron" --record "$dir/ground-rild.txt" --method time --integrator newmark \
        --device "viscous:story=$( [ "$stories" = 1 ] && echo 1 || echo 0 ):c=$viscous" --out "$dir/rild-run" > /dev/null
    python3 examples/opensees/nonlinear.py summarise "$dir/rild-run/timeseries.csv" "$stories" "$dir/rild-alone.json" > /dev/null
    python3 examples/opensees/nonlinear_compare.py "$dir" || status=1
done

NL=base-isolated-5story-nonlinear
C="$OUT/coupled"
LOOP_DT=0.0005
echo "== $NL coupled: OpenSees + rild site, the first 40 s of Kobe x 0.6 (stories yield) under CFB"
python3 examples/opensees/nonlinear.py write-grounds "$RECORD" 0.6 "$LOOP_DT" "$C" 40
raw="$C/ground-opensees.txt"
means="$C/ground-rild.txt"
SET=(--set "structure=\"$NL\"" --set 'integrator="newmark"')
$XTASK opensees-site "${SET[@]}" --set "records=[{\"name\": \"$raw\", \"scale\": 1.0}]" --record "$raw" \
    --write-ground "$C/ground.txt"
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
$XTASK opensees-site "${SET[@]}" --set "records=[{\"name\": \"$raw\", \"scale\": 1.0}]" --record "$raw" \
    --controller cfb --rates newmark-average-acceleration --port "$PORT" --connect-timeout 120 --step-timeout 30 \
    --out "$C/site" > "$C/site.log" 2>&1 &
SITE=$!
# Stop the site if anything below fails (it is ours; by its pid only).
trap 'kill "$SITE" 2>/dev/null || true' EXIT
timeout 600 python3 examples/opensees/building.py --fixture "fixtures/structures/$NL.ron" --ground "$C/ground.txt" \
    --device adapter --port "$PORT" --out "$C/coupled" > "$C/coupled.log"
wait "$SITE"
trap - EXIT
echo "== rild alone, the same RTHS: on the served ground, and on its step means (what OpenSees' step sees)"
for ground in "rild:$raw" "rild-step-means:$means"; do
    $XTASK rths base-isolated "${SET[@]}" --set "records=[{\"name\": \"${ground#*:}\", \"scale\": 1.0}]" \
        --controller cfb --out "$C/${ground%%:*}" --no-figures --json > "$C/${ground%%:*}.json"
done
echo "== the structure alone with a linear dashpot (400000 N·s/m): OpenSees against rild's Newmark–Newton"
python3 examples/opensees/building.py --fixture "fixtures/structures/$NL.ron" --ground "$C/ground.txt" \
    --device viscous:400000 --out "$C/viscous-opensees" > /dev/null
$XTASK response "fixtures/structures/$NL.ron" --record "$raw" --dt "$LOOP_DT" --method time --integrator newmark \
    --device "viscous:story=0:c=400000" --out "$C/viscous-rild" > /dev/null
python3 examples/opensees/nonlinear_coupled_compare.py "$C" || status=1
exit $status
