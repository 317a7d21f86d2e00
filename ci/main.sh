#!/usr/bin/env bash
# The README's first command: installs what is missing, builds adit (g++, Release), and runs
# the main job on the default input shipped in the repo: a real robot log (a cut of the
# Intel Research Lab bag, fixtures/logs/) imported into a frame log, checked, and replayed
# through the core. Outputs land in out/; a summary is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install-deps.sh
mkdir -p build out
echo "== building adit (build/gcc-release)"
CXX=g++ bash ci/build.sh gcc-release -DCMAKE_BUILD_TYPE=Release
adit=build/gcc-release/src/cli/adit
input=${1:-$(ls fixtures/logs/*.bag 2>/dev/null | head -n 1)}
echo "== adit import $input --out out/main.adit"
"$adit" import "$input" --out out/main.adit
echo "== adit log check out/main.adit"
"$adit" log check out/main.adit
echo "== adit replay out/main.adit --start --params fixtures/params/replay.yaml --out out/replay"
"$adit" replay out/main.adit --start --params fixtures/params/replay.yaml --out out/replay
echo "== done: the trace is out/replay/trace.jsonl, the summary out/replay/summary.json"
