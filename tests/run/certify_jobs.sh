#!/usr/bin/env bash
# certify_jobs.sh ADIT SCENARIO: `adit certify` a one-scenario catalogue over 4 seeds with one
# job and with three, into the same folder, and require the same report and the same files of
# every run byte for byte (the report reads runs in catalogue order, never completion order);
# without --frames no run keeps frames.adit, with it every run does, and it equals the log
# that `adit run` writes for that seed.
set -euo pipefail
adit=$1
scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/catalogue"
cp "$scenario" "$work/catalogue/"
name=$(basename "$scenario" .yaml)
"$adit" certify "$work/catalogue" --seeds 4 --jobs 1 --out "$work/out" --quiet > /dev/null || [ $? -eq 1 ]
mv "$work/out" "$work/one"
"$adit" certify "$work/catalogue" --seeds 4 --jobs 3 --out "$work/out" --quiet > /dev/null || [ $? -eq 1 ]
for f in report.md report.json; do cmp "$work/one/$f" "$work/out/$f"; done
for seed in 1 2 3 4; do
  for f in trace.jsonl truth.tum summary.json params.yaml; do cmp "$work/one/runs/$name/seed-$seed/$f" "$work/out/runs/$name/seed-$seed/$f"; done
  [ ! -e "$work/out/runs/$name/seed-$seed/frames.adit" ]
done
rm -rf "$work/out"
"$adit" certify "$work/catalogue" --seeds 2 --jobs 2 --frames --out "$work/out" --quiet > /dev/null || [ $? -eq 1 ]
"$adit" run "$scenario" --seed 2 --out "$work/run2" --quiet > /dev/null || [ $? -eq 1 ]
cmp "$work/run2/frames.adit" "$work/out/runs/$name/seed-2/frames.adit"
[ -e "$work/out/runs/$name/seed-1/frames.adit" ]
echo "certify: 1 job == 3 jobs; frame logs only with --frames, equal to adit run's"
