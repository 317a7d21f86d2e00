#!/bin/bash
# The issue-4 accuracy evaluation in one command (docs/results.md "2-D SLAM accuracy" and
# "2-D SLAM on the simulator's logs"): maps the simulator's bruceton and no_odometry logs
# (aligned ATE against their truth) and the four Kuemmerle et al. 2009 logs (relation error,
# all relations and those under 3 s, with the user CPU of each map run), one at a time, niced.
#
#   tests/bench/slam_eval.sh ADIT OUTDIR [adit map options...]
#   e.g. tests/bench/slam_eval.sh build/src/cli/adit /tmp/eval --no-refine-scans
#
# One line per case goes to OUTDIR/res.txt (and stdout). The simulator's logs are made once
# with `adit run` into OUTDIR/sim_* and reused when OUTDIR is run again. The real logs come
# from ADIT_DATA (default: ../shared/data next to the repository). Not run by CI: it takes
# about 2 minutes on an idle 2-core machine (longer when shared) and reads the shared data.
set -u
if [ $# -lt 2 ]; then
  echo "usage: $0 ADIT OUTDIR [adit map options...]" >&2
  exit 2
fi
adit=$(realpath "$1"); out=$2; shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
data=${ADIT_DATA:-$root/../shared/data}
for f in intel.orig.bag fr079.orig.bag mit-csail.clf fr-clinic_robotlaser.orig.bag; do
  [ -f "$data/carmen/inesctec_slam_benchmark/$f" ] || { echo "$0: missing $data/carmen/inesctec_slam_benchmark/$f (set ADIT_DATA)" >&2; exit 2; }
done
mkdir -p "$out" && : > "$out/res.txt"

for sim in bruceton no_odometry; do
  if [ ! -f "$out/sim_$sim/frames.adit" ]; then
    nice -n 19 "$adit" run "$root/fixtures/scenarios/$sim.yaml" --out "$out/sim_$sim" > "$out/sim_$sim.log" 2>&1 ||
      { echo "$0: adit run $sim failed (see $out/sim_$sim.log)" >&2; exit 1; }
  fi
  nice -n 19 "$adit" map "$out/sim_$sim/frames.adit" --out "$out/$sim" --no-grid --quiet "$@" > "$out/$sim.log" 2>&1 ||
    { echo "$0: adit map $sim failed (see $out/$sim.log)" >&2; exit 1; }
  ate=$("$adit" eval trajectory "$out/$sim/trajectory.tum" "$out/sim_$sim/truth.tum" | tail -1)
  python3 - "$sim" "$ate" >> "$out/res.txt" <<'PY'
import json, sys
a = json.loads(sys.argv[2])['aligned']
print(f"{sys.argv[1]} ATE_aligned_rmse {a['translation_rmse_m']:.4f} heading_rms_deg {a['heading_rms_deg']:.3f}")
PY
done

for case in intel:intel.orig.bag fr079:fr079.orig.bag mit-csail:mit-csail.clf fr-clinic:fr-clinic_robotlaser.orig.bag; do
  IFS=: read -r name log <<< "$case"
  /usr/bin/time -f "%U" -o "$out/$name.time" nice -n 19 "$adit" map "$data/carmen/inesctec_slam_benchmark/$log" \
    --out "$out/$name" --no-grid --quiet "$@" > "$out/$name.log" 2>&1 ||
    { echo "$0: adit map $name failed (see $out/$name.log)" >&2; exit 1; }
  all=$("$adit" eval relations "$out/$name/trajectory.tum" "$data/relations/$name.relations" | tail -1)
  short=$("$adit" eval relations "$out/$name/trajectory.tum" "$data/relations/$name.relations" --max-duration-s 3 | tail -1)
  python3 - "$name" "$all" "$short" "$(cat "$out/$name.time")" >> "$out/res.txt" <<'PY'
import json, sys
n, a, b, t = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3]), sys.argv[4]
print(f"{n} trans {a['translation_m']['mean']:.4f}+-{a['translation_m']['std']:.4f} "
      f"rot {a['rotation_deg']['mean']:.3f}+-{a['rotation_deg']['std']:.3f} "
      f"3s {b['translation_m']['mean']:.4f} rot3s {b['rotation_deg']['mean']:.3f} user {t}")
PY
done
cat "$out/res.txt"
