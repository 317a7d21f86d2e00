#!/usr/bin/env bash
# narrow_passage seed 38 (docs/navigation.md item 20): the vehicle arrives at the 1.5 m
# passage's mouth 0.2 rad into its right wall, backs up onto the passage's axis and goes
# through. Before the back-up this seed blocked at the mouth (through_narrows failed).
# Usage: back_up_seed38.sh ADIT_BIN   (run from the repository's root)
set -euo pipefail
adit=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0
"$adit" run fixtures/scenarios/narrow_passage.yaml --seed 38 --out "$out/run" --quiet > "$out/stdout.txt" || status=$?
[ -f "$out/run/summary.json" ] || { echo "FAIL: adit run wrote no summary (exit $status)"; exit 1; }
grep -q '"name":"back_up"' "$out/run/trace.jsonl" || { echo "FAIL: no back_up event in the trace"; exit 1; }
grep -q '"expectations_failed":0' "$out/run/summary.json" || { echo "FAIL: an expectation failed:"; cat "$out/stdout.txt"; exit 1; }
echo "back_up_seed38: backed up at the mouth, every expectation passes"
