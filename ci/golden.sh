#!/usr/bin/env bash
# The golden harness. ci/golden.sh ADIT_BIN [--update]
#
# For every case it runs adit twice, checks the two runs agree (determinism within one
# build), then compares each output file with golden/<case>/ byte for byte. On a mismatch
# it prints the first differing line with context and the one command that rewrites the
# golden files. --update rewrites them instead (review `git diff golden/` and say why in
# the commit).
#
# Cases: every real log in fixtures/logs/ (*.clf, *.log, *.log.gz, *.bag): imported to a
# frame log, then replayed with an operator start before the first frame and the params of
# fixtures/params/replay.yaml. Outputs per case: import.txt (the import summary),
# frames.sha256 (hash of the imported frame log), trace.jsonl.
#
# Scenario cases: every fixtures/scenarios/*.yaml run closed loop (`adit run`, seed 1); its
# outputs trace.jsonl, summary.json, truth.tum and frames.sha256 (the frame log's hash)
# against golden/scenarios/<name>/ (trace and truth gzipped). GOLDEN_CASES=scenarios (or logs) runs only one kind.
set -euo pipefail
adit=$(readlink -f "$1")
update=${2:-}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run_case() {  # run_case NAME INPUT OUTDIR
  local name=$1 input=$2 out=$3
  mkdir -p "$out"
  # Run inside $out with relative names, so no absolute path reaches an output.
  cp "$input" "$out/input.${input##*.}"
  (cd "$out" && "$adit" import "input.${input##*.}" --out frames.adit > import.txt &&
    sha256sum frames.adit > frames.sha256 &&
    "$adit" replay frames.adit --out replay --start --params "$root/fixtures/params/replay.yaml" --quiet > replay.txt &&
    mv replay/trace.jsonl trace.jsonl)
}

first_difference() {  # first_difference EXPECTED ACTUAL
  local line
  # cmp exits 1 on a difference: under pipefail and -e that would end the harness at the
  # first mismatch, before the other cases are compared and counted.
  line=$(cmp "$1" "$2" 2>/dev/null | sed -nE 's/.* line ([0-9]+)$/\1/p' || true)
  [ -n "$line" ] || line=1
  echo "   first difference at line $line of $1:"
  local from=$((line > 2 ? line - 2 : 1))
  echo "   --- golden"
  sed -n "${from},$((line + 2))p" "$1" | cut -c1-300 | sed 's/^/   /'
  echo "   --- now"
  sed -n "${from},$((line + 2))p" "$2" | cut -c1-300 | sed 's/^/   /'
}

run_scenario() {  # run_scenario SCENARIO OUTDIR
  local out=$2
  mkdir -p "$out"
  cp "$1" "$out/scenario.yaml"
  # A failing expectation (exit 1) is a finding the golden files record, not a harness error.
  local rc=0
  "$adit" run "$1" --seed 1 --out "$out/run" --quiet > "$out/run.txt" || rc=$?
  [ "$rc" -le 1 ] || { cat "$out/run.txt"; return 1; }
  (cd "$out/run" && sha256sum frames.adit > ../frames.sha256 && mv trace.jsonl summary.json truth.tum ..)
}

compare_case() {  # compare_case GOLDEN_DIR NAME FILES...
  local dir=$1 name=$2
  shift 2
  for file in "$@"; do
    if ! cmp -s "$work/a/$name/$file" "$work/b/$name/$file"; then
      echo "FAIL $name/$file: two runs of the same build differ (nondeterminism)"
      first_difference "$work/a/$name/$file" "$work/b/$name/$file"
      failures=$((failures + 1))
      continue
    fi
    golden="$dir/$name/$file"
    # Large text goldens (scenario traces and truths) are kept gzipped (gzip -n: no name or
    # time in the header) and compared decompressed, byte for byte.
    if [ "$update" != "--update" ] && [ -f "$golden.gz" ]; then
      mkdir -p "$work/golden/$name"
      gzip -dc "$golden.gz" > "$work/golden/$name/$file"
      golden="$work/golden/$name/$file"
    fi
    if [ "$update" = "--update" ]; then
      mkdir -p "$(dirname "$golden")"
      case "$file" in
        trace.jsonl|truth.tum) gzip -n -9 -c "$work/a/$name/$file" > "$golden.gz" ;;
        *) cp "$work/a/$name/$file" "$golden" ;;
      esac
    elif [ ! -f "$golden" ]; then
      echo "FAIL $name/$file: no golden file $golden"
      failures=$((failures + 1))
    elif ! cmp -s "$golden" "$work/a/$name/$file"; then
      echo "FAIL $name/$file differs from $golden"
      first_difference "$golden" "$work/a/$name/$file"
      failures=$((failures + 1))
    else
      echo "ok   $name/$file"
    fi
  done
}

failures=0
cases=0
shopt -s nullglob
if [ "${GOLDEN_CASES:-all}" != "logs" ]; then
  for scenario in fixtures/scenarios/*.yaml; do
    name=$(basename "$scenario" .yaml)
    # GOLDEN_SKIP: scenario names left out of this run (the Debug build skips the long
    # Mathies mission; the Release builds pin its bytes).
    case " ${GOLDEN_SKIP:-} " in *" $name "*) echo "skip $name (GOLDEN_SKIP)"; continue ;; esac
    cases=$((cases + 1))
    run_scenario "$scenario" "$work/a/$name"
    run_scenario "$scenario" "$work/b/$name"
    compare_case golden/scenarios "$name" trace.jsonl summary.json truth.tum frames.sha256
  done
fi
logs=()
if [ "${GOLDEN_CASES:-all}" != "scenarios" ]; then
  logs=(fixtures/logs/*.clf fixtures/logs/*.log fixtures/logs/*.log.gz fixtures/logs/*.bag)
fi
for input in "${logs[@]}"; do
  name=$(basename "$input")
  cases=$((cases + 1))
  run_case "$name" "$input" "$work/a/$name"
  run_case "$name" "$input" "$work/b/$name"
  for file in import.txt frames.sha256 trace.jsonl; do
    if ! cmp -s "$work/a/$name/$file" "$work/b/$name/$file"; then
      echo "FAIL $name/$file: two runs of the same build differ (nondeterminism)"
      first_difference "$work/a/$name/$file" "$work/b/$name/$file"
      failures=$((failures + 1))
      continue
    fi
    golden="golden/logs/$name/$file"
    if [ "$update" = "--update" ]; then
      mkdir -p "$(dirname "$golden")"
      cp "$work/a/$name/$file" "$golden"
    elif [ ! -f "$golden" ]; then
      echo "FAIL $name/$file: no golden file $golden"
      failures=$((failures + 1))
    elif ! cmp -s "$golden" "$work/a/$name/$file"; then
      echo "FAIL $name/$file differs from $golden"
      first_difference "$golden" "$work/a/$name/$file"
      failures=$((failures + 1))
    else
      echo "ok   $name/$file"
    fi
  done
done

if [ "$cases" -eq 0 ]; then
  echo "golden: no cases found in fixtures/logs or fixtures/scenarios"
  exit 1
fi
if [ "$update" = "--update" ]; then
  echo "golden: rewrote golden/ for $cases cases; review with: git diff golden/"
  exit 0
fi
if [ "$failures" -gt 0 ]; then
  echo "golden: $failures mismatches. If the change is intended, rewrite the golden files with:"
  echo "   bash ci/golden.sh $adit --update"
  echo "and say why in the commit."
  exit 1
fi
echo "golden: $cases cases match"
