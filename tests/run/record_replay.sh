#!/usr/bin/env bash
# record_replay.sh ADIT SCENARIO: `adit run` the scenario, replay its frame log with its
# params, and require the replayed trace to equal the recorded one byte for byte; run it a
# second time and require every file of the run to be identical.
set -euo pipefail
adit=$1
scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$adit" run "$scenario" --out "$work/a" --quiet > "$work/run.txt" || [ $? -eq 1 ]
"$adit" replay "$work/a/frames.adit" --params "$work/a/params.yaml" --out "$work/replay" --quiet > /dev/null
cmp "$work/a/trace.jsonl" "$work/replay/trace.jsonl"
"$adit" run "$scenario" --out "$work/b" --quiet > /dev/null || [ $? -eq 1 ]
for f in frames.adit trace.jsonl truth.tum summary.json params.yaml; do cmp "$work/a/$f" "$work/b/$f"; done
tail -1 "$work/run.txt" | grep -q "^adit run $scenario --seed 1 --out $work/a  # commit "
echo "record == replay; two runs identical"
