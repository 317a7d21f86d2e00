#!/usr/bin/env bash
# The command line's contract, end to end: exit codes (0 fine, 1 bad or incomplete input,
# 2 unreadable), messages naming file and line or record and byte, and recovery of a cut
# log by `log cat`. Usage: cli_test.sh ADIT_BIN REPO_ROOT
set -u
adit=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
expect() {  # expect NAME WANT_EXIT GOT_EXIT
  if [ "$2" != "$3" ]; then echo "FAIL $1: exit $3, want $2"; failures=$((failures + 1)); else echo "ok   $1"; fi
}
contains() {  # contains NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then echo "ok   $1"; else echo "FAIL $1: no '$3' in:"; cat "$2"; failures=$((failures + 1)); fi
}
same() {  # same NAME FILE_A FILE_B: byte-identical
  if cmp -s "$2" "$3"; then echo "ok   $1"; else echo "FAIL $1: $2 and $3 differ"; failures=$((failures + 1)); fi
}

"$adit" import "$root/fixtures/logs/mit-csail-head300.clf" --out "$work/a.adit" > "$work/out" 2>&1
expect "import a CARMEN log" 0 $?
"$adit" log check "$work/a.adit" > "$work/out" 2>&1
expect "log check of a whole log" 0 $?
contains "log check counts the frames" "$work/out" "valid: 594 frames"

"$adit" log cat "$work/a.adit" > "$work/cat" 2>&1
expect "log cat of a whole log" 0 $?
lines=$(wc -l < "$work/cat")
expect "log cat prints a header line and 594 frames" 595 "$lines"

head -c 50000 "$work/a.adit" > "$work/cut.adit"
"$adit" log check "$work/cut.adit" > "$work/out" 2>&1
expect "log check of a cut log" 1 $?
contains "the cut is named with record and byte" "$work/out" "truncated tail"
"$adit" log cat "$work/cut.adit" > "$work/cat" 2> "$work/err"
expect "log cat of a cut log" 1 $?
contains "log cat says what it dropped" "$work/err" "bytes dropped"
[ "$(wc -l < "$work/cat")" -gt 10 ] && echo "ok   log cat recovers frames of a cut log" ||
  { echo "FAIL log cat recovered nothing"; failures=$((failures + 1)); }

"$adit" log check "$work/missing.adit" > "$work/out" 2>&1
expect "log check of a missing file" 2 $?

printf 'FLASER 3 1.0 2.0\n' > "$work/bad.clf"
"$adit" import "$work/bad.clf" --out "$work/b.adit" > "$work/out" 2>&1
expect "import of a malformed CARMEN line" 1 $?
contains "the malformed line is named FILE:LINE" "$work/out" "bad.clf:1:"

printf 'vehicle:\n  widht_m: 1\n' > "$work/p.yaml"
"$adit" params print --params "$work/p.yaml" > "$work/out" 2>&1
expect "params with an unknown key" 1 $?
contains "the unknown key is named with its line" "$work/out" "p.yaml:2: unknown key 'vehicle.widht_m'"

"$adit" replay "$work/a.adit" --out "$work/r" --start --quiet > "$work/out" 2>&1
expect "replay of a whole log" 0 $?
[ -s "$work/r/trace.jsonl" ] && [ -s "$work/r/summary.json" ] && echo "ok   replay writes trace and summary" ||
  { echo "FAIL replay outputs missing"; failures=$((failures + 1)); }

"$adit" map "$root/fixtures/logs/intel-first60s.bag" --out "$work/map" > "$work/out" 2>&1
expect "map of a real bag" 0 $?
scans=$("$adit" import "$root/fixtures/logs/intel-first60s.bag" --out "$work/i.adit" | sed -nE 's/.*\(([0-9]+) laser scans.*/\1/p')
expect "map writes one TUM pose per scan" "$scans" "$(wc -l < "$work/map/trajectory.tum")"
contains "map writes a map_server YAML" "$work/map/map.yaml" "image: map.pgm"
[ "$(head -c 2 "$work/map/map.pgm")" = "P5" ] && echo "ok   map writes a binary PGM" ||
  { echo "FAIL map.pgm is not P5"; failures=$((failures + 1)); }


# --params: the core's params file; its slam section is used. 2.5 m maps make more of them.
"$adit" map "$root/fixtures/logs/intel-first60s.bag" --out "$work/map25" --no-grid --quiet \
  --params "$root/fixtures/params/slam-2.5m-maps.yaml" > "$work/out25" 2>&1
expect "map with --params" 0 $?
maps5=$(grep -o '"local_maps":[0-9]*' "$work/out" | cut -d: -f2)
maps25=$(grep -o '"local_maps":[0-9]*' "$work/out25" | cut -d: -f2)
[ -n "$maps5" ] && [ -n "$maps25" ] && [ "$maps25" -gt "$maps5" ] && echo "ok   map --params changes the local map length ($maps5 -> $maps25 maps)" ||
  { echo "FAIL map --params: local maps '$maps5' -> '$maps25'"; failures=$((failures + 1)); }
# A file's use_odometry: false holds against the flags' defaults (the flags only switch off):
# the same trajectory as --no-odometry, and not the one with odometry.
printf 'slam:\n  use_odometry: false\n' > "$work/noodo.yaml"
"$adit" map "$root/fixtures/logs/intel-first60s.bag" --out "$work/map_fileno" --no-grid --quiet \
  --params "$work/noodo.yaml" > /dev/null 2>&1
expect "map with use_odometry: false in the params file" 0 $?
"$adit" map "$root/fixtures/logs/intel-first60s.bag" --out "$work/map_flagno" --no-grid --quiet --no-odometry > /dev/null 2>&1
expect "map --no-odometry" 0 $?
cmp -s "$work/map_fileno/trajectory.tum" "$work/map_flagno/trajectory.tum" &&
  ! cmp -s "$work/map_fileno/trajectory.tum" "$work/map/trajectory.tum" &&
  echo "ok   map: the params file's use_odometry: false is kept (= --no-odometry, != with odometry)" ||
  { echo "FAIL map: the params file's use_odometry: false was not kept"; failures=$((failures + 1)); }
printf 'slam:\n  local_map_distnce_m: 2.5\n' > "$work/bad.yaml"
"$adit" map "$root/fixtures/logs/intel-first60s.bag" --out "$work/map_bad" --params "$work/bad.yaml" > "$work/out" 2>&1
expect "map with a bad params file" 1 $?
contains "map names the params file, line and key" "$work/out" "bad.yaml:2: unknown key 'slam.local_map_distnce_m'"
[ ! -e "$work/map_bad" ] && echo "ok   map with bad params creates no output folder" ||
  { echo "FAIL map with bad params created its output folder"; failures=$((failures + 1)); }

# The scan-level refinement after SLAM is on by default; one pose per scan as before. fr079's
# first minute has a revisit, so the refinement moves the trajectory there.
# --no-refine-scans and the params file's scan_refinement.enabled: false switch it off (the
# same bytes); --refine-scans switches it back on against the file. A bad --refine-param fails
# before the log is read and makes no output folder.
fr079="$root/fixtures/logs/fr079-first60s.bag"
"$adit" map "$fr079" --out "$work/map_refined" --no-grid --quiet > "$work/out" 2>&1
expect "map fr079 (refinement on by default)" 0 $?
contains "map reports the refinement's counts" "$work/map_refined/summary.json" '"scan_refinement":{"key_scans":'
contains "map's refinement is applied on fr079" "$work/map_refined/summary.json" '"applied":true'
[ -s "$work/map_refined/scan_edges.jsonl" ] && echo "ok   map writes the cross-pass edges" ||
  { echo "FAIL map wrote no scan_edges.jsonl"; failures=$((failures + 1)); }
"$adit" map "$fr079" --out "$work/map_unrefined" --no-grid --quiet --no-refine-scans > /dev/null 2>&1
expect "map --no-refine-scans" 0 $?
! grep -q scan_refinement "$work/map_unrefined/summary.json" && [ ! -e "$work/map_unrefined/scan_edges.jsonl" ] &&
  ! cmp -s "$work/map_unrefined/trajectory.tum" "$work/map_refined/trajectory.tum" &&
  echo "ok   map --no-refine-scans: no refinement, another trajectory" ||
  { echo "FAIL map --no-refine-scans still refined (or the refinement changed nothing)"; failures=$((failures + 1)); }
printf 'scan_refinement:\n  enabled: false\n' > "$work/norefine.yaml"
"$adit" map "$fr079" --out "$work/map_filenoref" --no-grid --quiet --params "$work/norefine.yaml" > /dev/null 2>&1
expect "map with scan_refinement.enabled: false in the params file" 0 $?
same "map: the params file's scan_refinement.enabled: false = --no-refine-scans" \
  "$work/map_filenoref/trajectory.tum" "$work/map_unrefined/trajectory.tum"
"$adit" map "$fr079" --out "$work/map_fileforce" --no-grid --quiet --params "$work/norefine.yaml" --refine-scans > /dev/null 2>&1
expect "map --refine-scans against the file" 0 $?
same "map --refine-scans overrides the file's enabled: false" \
  "$work/map_fileforce/trajectory.tum" "$work/map_refined/trajectory.tum"
# The file's refinement parameters are used: every match rejected gives the unrefined bytes.
printf 'scan_refinement:\n  correction_m_max: 0.000000001\n  correction_rad_max: 0.000000001\n' > "$work/strict.yaml"
"$adit" map "$fr079" --out "$work/map_strict" --no-grid --quiet --params "$work/strict.yaml" > /dev/null 2>&1
expect "map with scan_refinement parameters in the params file" 0 $?
same "map: the params file's scan_refinement fields are used" \
  "$work/map_strict/trajectory.tum" "$work/map_unrefined/trajectory.tum"
printf 'slam:\n  recent_scans: 5\nscan_refinement:\n  match_evry: 3\n' > "$work/badref.yaml"
"$adit" map "$fr079" --out "$work/map_badfile" --params "$work/badref.yaml" > "$work/out" 2>&1
expect "map with a bad scan_refinement key" 1 $?
contains "map names the file, line and refinement key" "$work/out" "badref.yaml:4: unknown key 'scan_refinement.match_evry'"
"$adit" map "$fr079" --out "$work/map_both" --refine-scans --no-refine-scans > /dev/null 2>&1
[ $? -ne 0 ] && [ ! -e "$work/map_both" ] && echo "ok   map --refine-scans --no-refine-scans is refused" ||
  { echo "FAIL map accepted --refine-scans with --no-refine-scans"; failures=$((failures + 1)); }
# --laser-mount replaces the log's laser mount (fr079's tf: 0.04 m forward): another trajectory;
# a malformed one fails before the log is read and makes no output folder.
"$adit" map "$fr079" --out "$work/map_mount" --no-grid --quiet --laser-mount 0,0,0 > /dev/null 2>&1
expect "map --laser-mount 0,0,0" 0 $?
! cmp -s "$work/map_mount/trajectory.tum" "$work/map_refined/trajectory.tum" &&
  echo "ok   map --laser-mount changes the trajectory" ||
  { echo "FAIL map --laser-mount changed nothing"; failures=$((failures + 1)); }
"$adit" map "$fr079" --out "$work/map_badmount" --laser-mount 0.1,0 > "$work/out" 2>&1
expect "map with a bad --laser-mount" 1 $?
contains "map names the bad --laser-mount" "$work/out" "--laser-mount 0.1,0: expected X,Y,YAW (m, m, rad)"
[ ! -e "$work/map_badmount" ] && echo "ok   map with a bad --laser-mount creates no output folder" ||
  { echo "FAIL map with a bad --laser-mount created its output folder"; failures=$((failures + 1)); }
"$adit" params print --map > "$work/mapparams.yaml"
expect "params print --map" 0 $?
contains "params print --map shows the refinement group" "$work/mapparams.yaml" "scan_refinement:  # adit map only"
"$adit" map "$root/fixtures/logs/intel-first60s.bag" --out "$work/map_badref" --refine-param match_evry=3 > "$work/out" 2>&1
expect "map with a bad --refine-param" 1 $?
contains "map names the bad --refine-param" "$work/out" "--refine-param match_evry=3: no parameter match_evry"
[ ! -e "$work/map_badref" ] && echo "ok   map with a bad --refine-param creates no output folder" ||
  { echo "FAIL map with a bad --refine-param created its output folder"; failures=$((failures + 1)); }

if [ "$failures" -gt 0 ]; then echo "cli: $failures failures"; exit 1; fi
echo "cli: all checks pass"
