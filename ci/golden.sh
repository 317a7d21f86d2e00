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
  line=$(cmp "$1" "$2" 2>/dev/null | sed -nE 's/.* line ([0-9]+)$/\1/p')
  [ -n "$line" ] || line=1
  echo "   first difference at line $line of $1:"
  local from=$((line > 2 ? line - 2 : 1))
  echo "   --- golden"
  sed -n "${from},$((line + 2))p" "$1" | cut -c1-300 | sed 's/^/   /'
  echo "   --- now"
  sed -n "${from},$((line + 2))p" "$2" | cut -c1-300 | sed 's/^/   /'
}

failures=0
cases=0
shopt -s nullglob
for input in fixtures/logs/*.clf fixtures/logs/*.log fixtures/logs/*.log.gz fixtures/logs/*.bag; do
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
  echo "golden: no cases found in fixtures/logs"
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
