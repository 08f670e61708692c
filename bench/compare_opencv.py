#!/usr/bin/env python3
"""Accuracy of every `handeye` method against OpenCV's implementation of the same method.

On simulated runs (`handeye simulate`, both setups, many seeds) each method's X is compared with the
truth; the RMS rotation and translation errors over the seeds are tabulated for handeye and for OpenCV
on exactly the same stations, with the ratio handeye / OpenCV (Daniilidis is also compared with
OpenCV's Park, since OpenCV's own Daniilidis is unstable). Writes a Markdown table to stdout.

Needs: numpy, opencv-python-headless (pip). Build first: cargo build --release.
Usage: python3 bench/compare_opencv.py [--seeds 100] [--binary target/release/handeye]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

HAND_EYE = {
    "tsai": cv2.CALIB_HAND_EYE_TSAI,
    "park": cv2.CALIB_HAND_EYE_PARK,
    "horaud": cv2.CALIB_HAND_EYE_HORAUD,
    "andreff": cv2.CALIB_HAND_EYE_ANDREFF,
    "daniilidis": cv2.CALIB_HAND_EYE_DANIILIDIS,
}
ROBOT_WORLD = {"shah": cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH, "li": cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI}
OURS_ONLY = ["ml", "shiu-ahmad"]
METHODS = OURS_ONLY + list(HAND_EYE) + list(ROBOT_WORLD)
CONFIGS = [
    # label, stations, sensor rot deg, sensor trans mm, robot rot deg, robot trans mm
    ("20 st., sensor 0.1°/1 mm, robot 0.01°/0.1 mm", 20, 0.1, 1.0, 0.01, 0.1),
    ("10 st., sensor 0.2°/2 mm, robot 0.01°/0.1 mm", 10, 0.2, 2.0, 0.01, 0.1),
]


def quat_to_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def read_stations(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    names = lines[0].strip().split(",")
    out = []
    for line in lines[1:]:
        v = dict(zip(names, map(float, line.strip().split(","))))
        pose = []
        for who in ("robot", "sensor"):
            t = np.eye(4)
            t[:3, :3] = quat_to_matrix(*(v[f"{who}_q{c}"] for c in "wxyz"))
            t[:3, 3] = [v[f"{who}_t{c}"] for c in "xyz"]
            pose.append(t)
        out.append(pose)
    return out


def error(estimate, truth):
    r = estimate[:3, :3].T @ truth[:3, :3]
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2))))
    return angle, 1e3 * np.linalg.norm(estimate[:3, 3] - truth[:3, 3])


def homogeneous(r, t):
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = np.ravel(t)
    return m


def opencv_solutions(stations, setup):
    """X from each OpenCV method, or None where it failed or returned non-finite numbers."""
    # Eye-to-hand is eye-in-hand with gripper_T_base in place of base_T_gripper (both here and in handeye).
    t6 = [p[0] if setup == "eye-in-hand" else np.linalg.inv(p[0]) for p in stations]
    obj = [p[1] for p in stations]
    out = {}
    for name, flag in HAND_EYE.items():
        try:
            r, t = cv2.calibrateHandEye([m[:3, :3] for m in t6], [m[:3, 3].reshape(3, 1) for m in t6],
                                        [m[:3, :3] for m in obj], [m[:3, 3].reshape(3, 1) for m in obj], method=flag)
            x = homogeneous(r, t)
            out[name] = x if np.all(np.isfinite(x)) else None
        except cv2.error:
            out[name] = None
    inv_t6 = [np.linalg.inv(m) for m in t6]
    for name, flag in ROBOT_WORLD.items():
        try:
            _, _, r, t = cv2.calibrateRobotWorldHandEye([m[:3, :3] for m in obj], [m[:3, 3].reshape(3, 1) for m in obj],
                                                         [m[:3, :3] for m in inv_t6], [m[:3, 3].reshape(3, 1) for m in inv_t6],
                                                         method=flag)
            x = np.linalg.inv(homogeneous(r, t))
            out[name] = x if np.all(np.isfinite(x)) else None
        except cv2.error:
            out[name] = None
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "handeye"))
    args = ap.parse_args()
    tmp = tempfile.mkdtemp()
    print(f"OpenCV {cv2.__version__}, {args.seeds} seeds per row; RMS over seeds of the error of X.\n")
    print("| setup | run | method | handeye rot [deg] | OpenCV rot [deg] | ratio | handeye trans [mm] | OpenCV trans [mm] | ratio | OpenCV failures |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    worst = 0.0
    for setup in ("eye-in-hand", "eye-to-hand"):
        for label, n, sr, st, rr, rt in CONFIGS:
            sq = {m: [0.0, 0.0] for m in METHODS}
            cq = {m: [0.0, 0.0] for m in METHODS}
            fails = {m: 0 for m in METHODS}
            for seed in range(args.seeds):
                csv, truth = os.path.join(tmp, "s.csv"), os.path.join(tmp, "t.json")
                subprocess.run([args.binary, "simulate", "--stations", str(n), "--setup", setup, "--seed", str(seed),
                                "--rot-noise-deg", str(sr), "--trans-noise-mm", str(st),
                                "--robot-rot-noise-deg", str(rr), "--robot-trans-noise-mm", str(rt),
                                "--out", csv, "--truth", truth, "--force"], check=True)
                x_true = np.array(json.load(open(truth))["transform"]["matrix"])
                ours = json.loads(subprocess.run([args.binary, "solve", csv, "--setup", setup, "--method", "all",
                                                  "--format", "json"], check=True, capture_output=True).stdout)
                for item in ours:
                    r, t = error(np.array(item["transform"]["matrix"]), x_true)
                    sq[item["method"]][0] += r * r
                    sq[item["method"]][1] += t * t
                theirs = opencv_solutions(read_stations(csv), setup)
                for m, x in theirs.items():
                    if x is None:
                        fails[m] += 1
                        continue
                    r, t = error(x, x_true)
                    cq[m][0] += r * r
                    cq[m][1] += t * t
            for m in METHODS:
                s_r, s_t = (math.sqrt(v / args.seeds) for v in sq[m])
                if m in OURS_ONLY:
                    print(f"| {setup} | {label} | {m} | {s_r:.4f} | – | – | {s_t:.3f} | – | – | – |")
                    continue
                good = max(args.seeds - fails[m], 1)
                c_r, c_t = (math.sqrt(v / good) for v in cq[m])
                print(f"| {setup} | {label} | {m} | {s_r:.4f} | {c_r:.4f} | {s_r / c_r:.3f} | {s_t:.3f} | {c_t:.3f} | "
                      f"{s_t / c_t:.3f} | {fails[m]} |")
                ref = "park" if m == "daniilidis" else m
                ref_r, ref_t = (math.sqrt(v / max(args.seeds - fails[ref], 1)) for v in cq[ref])
                worst = max(worst, s_r / ref_r, s_t / ref_t)
                if m == "daniilidis":
                    print(f"| {setup} | {label} | daniilidis vs OpenCV park | {s_r:.4f} | {ref_r:.4f} | {s_r / ref_r:.3f} | "
                          f"{s_t:.3f} | {ref_t:.3f} | {s_t / ref_t:.3f} | – |")
    print(f"\nWorst ratio handeye / OpenCV (Daniilidis against OpenCV's Park): {worst:.3f}")
    print("\nClean data, 3 stations: runs (of %d per setup) where X is off by more than 1e-6 rad or 1e-6 m, "
          "or no finite answer came back.\n" % args.seeds)
    print("| setup | method | handeye | OpenCV |")
    print("|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        bad_ours = {m: 0 for m in METHODS}
        bad_cv = {m: 0 for m in METHODS}
        for seed in range(args.seeds):
            csv, truth = os.path.join(tmp, "s.csv"), os.path.join(tmp, "t.json")
            subprocess.run([args.binary, "simulate", "--stations", "3", "--setup", setup, "--seed", str(seed),
                            "--out", csv, "--truth", truth, "--force"], check=True)
            x_true = np.array(json.load(open(truth))["transform"]["matrix"])
            run = subprocess.run([args.binary, "solve", csv, "--setup", setup, "--method", "all", "--format", "json"],
                                 capture_output=True)
            ours = {item["method"]: item for item in json.loads(run.stdout)} if run.returncode == 0 else {}
            for m in METHODS:
                item = ours.get(m)
                if item is None or "transform" not in item:
                    bad_ours[m] += 1
                    continue
                r, t = error(np.array(item["transform"]["matrix"]), x_true)
                bad_ours[m] += (math.radians(r) > 1e-6 or t * 1e-3 > 1e-6)
            for m, x in opencv_solutions(read_stations(csv), setup).items():
                if x is None:
                    bad_cv[m] += 1
                    continue
                r, t = error(x, x_true)
                bad_cv[m] += (math.radians(r) > 1e-6 or t * 1e-3 > 1e-6)
        for m in METHODS:
            print(f"| {setup} | {m} | {bad_ours[m]} | {bad_cv[m] if m not in OURS_ONLY else '–'} |")
    return 0 if worst <= 1.1 else 1


if __name__ == "__main__":
    sys.exit(main())
