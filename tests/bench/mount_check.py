#!/usr/bin/env python3
"""Estimates a horizontal laser's mount (x, y on the base) from a log's own data, without
ground truth: hand-eye calibration of the laser's motion against the odometry's in turns.

    adit map LOG --out LO --no-odometry --no-refine-scans --quiet    # laser-only motion
    adit map LOG --out OD --odometry-only --quiet                    # odometry at the scan stamps
    tests/bench/mount_check.py LO/trajectory.tum OD/trajectory.tum MOUNT_X_M [DT_S]

MOUNT_X_M is the x of the mount the LO run used (the log's, or --laser-mount's): LO's base
poses times that mount are the laser's poses, whatever mount was assumed. For each pair of
scans DT_S apart (default 1 s) in which the odometry turned > 0.15 rad and the two headings
agree within 0.05 rad, the lever arm t solves (R_odom - I) t = t_laser - t_odom (a laser ahead
of the rotation centre moves on a circle when the base turns on the spot); the pairs are
solved together by least squares with Huber weights (2 cm). docs/results.md, session 12:
fr079's tf says x = 0.04 m, this says 0.00-0.005 m; fr-clinic's tf 0.22 m, this 0.20-0.21 m.
"""
import math
import sys


def load_tum(path):
    poses = {}
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            t, x, y, _z, _qx, _qy, qz, qw = map(float, line.split())
            poses[round(t, 6)] = (x, y, 2.0 * math.atan2(qz, qw))
    return poses


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    laser_only, odometry = load_tum(sys.argv[1]), load_tum(sys.argv[2])
    mount = (float(sys.argv[3]), 0.0, 0.0)
    dt_s = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    stamps = sorted(set(laser_only) & set(odometry))
    rows = []  # (2x2 matrix, right-hand side)
    j = 0
    for t in stamps:
        while j < len(stamps) and stamps[j] < t + dt_s:
            j += 1
        if j >= len(stamps):
            break
        laser = compose(inverse(compose(laser_only[t], mount)), compose(laser_only[stamps[j]], mount))
        odom = compose(inverse(odometry[t]), odometry[stamps[j]])
        if abs(wrap(odom[2])) < 0.15 or abs(wrap(odom[2] - laser[2])) > 0.05:
            continue
        c, s = math.cos(odom[2]), math.sin(odom[2])
        rows.append((((c - 1.0, -s), (s, c - 1.0)), (laser[0] - odom[0], laser[1] - odom[1])))
    if len(rows) < 10:
        sys.exit(f"mount_check: only {len(rows)} turning pairs: too few to estimate a mount")

    def solve(weights):
        a11 = a12 = a22 = b1 = b2 = 0.0
        for (m, r), w in zip(rows, weights):
            for k in range(2):
                p, q = m[k]
                a11 += w * p * p
                a12 += w * p * q
                a22 += w * q * q
                b1 += w * p * r[k]
                b2 += w * q * r[k]
        det = a11 * a22 - a12 * a12
        return ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det)

    def residuals(x):
        return [max(abs(m[0][0] * x[0] + m[0][1] * x[1] - r[0]), abs(m[1][0] * x[0] + m[1][1] * x[1] - r[1]))
                for m, r in rows]

    x = solve([1.0] * len(rows))
    for _ in range(10):
        x = solve([min(1.0, 0.02 / max(e, 1e-9)) for e in residuals(x)])
    e = sorted(residuals(x))
    print(f"turning pairs {len(rows)}  mount estimate x_m {x[0]:+.4f} y_m {x[1]:+.4f}  "
          f"(run's mount x_m {mount[0]:+.3f})  median residual {e[len(e) // 2]:.4f} m")


if __name__ == '__main__':
    main()
