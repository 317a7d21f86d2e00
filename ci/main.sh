#!/usr/bin/env bash
# The README's first command: installs what is missing, builds adit (g++, Release), and runs
# the main job on the default inputs shipped in the repo:
#  1. a real robot log (a cut of the Intel Research Lab bag, fixtures/logs/) imported into a
#     frame log, checked, and replayed through the core with SLAM on;
#  2. the default mine mission, `mathies` (fixtures/scenarios/): the simulator and the core
#     closed loop, with its expectations judged in out/mathies/summary.json.
# Outputs land in out/; a summary is printed at the end of each step.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install-deps.sh
mkdir -p build out
echo "== building adit (build/gcc-release)"
CXX=g++ bash ci/build.sh gcc-release -DCMAKE_BUILD_TYPE=Release
adit=build/gcc-release/src/cli/adit
input=${1:-fixtures/logs/intel-first60s.bag}
echo "== adit import $input --out out/main.adit"
"$adit" import "$input" --out out/main.adit
echo "== adit log check out/main.adit"
"$adit" log check out/main.adit
echo "== adit replay out/main.adit --start --params fixtures/params/replay.yaml --out out/replay"
"$adit" replay out/main.adit --start --params fixtures/params/replay.yaml --out out/replay
echo "== adit run fixtures/scenarios/mathies.yaml --out out/mathies"
# adit run exits 1 when an expectation fails; today's reactive core fails some of the
# mission's (docs/requirements.md), which the summary reports. That is a finding, not a
# broken job, so it does not stop this script.
mission_status=0
"$adit" run fixtures/scenarios/mathies.yaml --out out/mathies || mission_status=$?
[ "$mission_status" -le 1 ] || exit "$mission_status"
echo "== done: out/replay/ (trace.jsonl, summary.json) and out/mathies/ (frames.adit, trace.jsonl, truth.tum, summary.json)"
[ "$mission_status" -eq 0 ] || echo "   the mission missed expectations: see out/mathies/summary.json"
