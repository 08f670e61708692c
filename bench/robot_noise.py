#!/usr/bin/env python3
"""Whose noise it is, from pictures (issue 17): renders by `handeye simulate --images` with the robot's
recorded poses off by a known noise, solved by `handeye solve --target` as a user would (the robot's
noise estimated with X), against the same fit given the true robot noise, the fit that takes the
robot as exact (the default before), and Park & Martin on the pictures' PnP poses. Also whether the
reported covariance holds: the share of runs inside the 95 % ellipsoid (chi-square, 6 dof, < 12.59)
and the median |error| / sigma per axis (a Gaussian's is 0.674).

Needs: numpy, scipy (pip). Build first: cargo build --release.
Usage: python3 bench/robot_noise.py [--seeds 8] [--binary target/release/handeye]
"""
import argparse
import json
import math
import os
import subprocess
import tempfile

import numpy as np
from scipy.spatial.transform import Rotation

TARGET = "chessboard:9x6:0.025"
CHI2_6_95 = 12.592


def solve(binary, stations, setup, extra=()):
    out = subprocess.run([binary, "solve", stations, "--setup", setup, "--target", TARGET, "--format", "json",
                          "--allow-undetermined", *extra], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout)


def error(report, truth):
    """X's error as the covariance states it: rotation δ with R_true = exp([δ]x) R_est, then t_true − t_est."""
    x, t = np.array(report["transform"]["matrix"]), np.array(truth["transform"]["matrix"])
    d = Rotation.from_matrix(t[:3, :3] @ x[:3, :3].T).as_rotvec()
    return np.concatenate([d, t[:3, 3] - x[:3, 3]])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--binary", default="target/release/handeye")
    args = parser.parse_args()
    cases = [("robot 0.1°/0.5 mm", 0.1, 0.5), ("robot 0.2°/1 mm", 0.2, 1.0), ("robot exact", 0.0, 0.0)]
    fits = {
        "default": lambda r, t: (),
        "given": lambda r, t: ("--robot-rot-noise-deg", str(r), "--robot-trans-noise-mm", str(t)),
        "robot as exact": lambda r, t: ("--robot-rot-noise-deg", "0", "--robot-trans-noise-mm", "0"),
        "park (PnP poses)": lambda r, t: ("--method", "park"),
    }
    print(f"Renders 640x480, the true camera given, {args.seeds} seeds a row. RMS error of X: rotation ° / "
          f"translation mm.\n")
    print("| setup | robot noise | stations | default | given the true robot noise | robot as exact (before) | "
          "park on PnP poses | default / given | in 95 % (default) | median \\|e\\|/σ (default) | "
          "robot noise estimated (mean) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        for label, rot, trans in cases:
            for n in (8, 20):
                errors = {k: [] for k in fits}
                inside, ratios, estimated = 0, [], []
                for seed in range(1, args.seeds + 1):
                    with tempfile.TemporaryDirectory() as tmp:
                        stations, truth_file = os.path.join(tmp, "stations.csv"), os.path.join(tmp, "truth.json")
                        subprocess.run([binary_path(args), "simulate", "--stations", str(n), "--setup", setup,
                                        "--seed", str(seed), "--robot-rot-noise-deg", str(rot),
                                        "--robot-trans-noise-mm", str(trans), "--images",
                                        os.path.join(tmp, "pictures"), "--out", stations, "--truth", truth_file],
                                       check=True, capture_output=True)
                        with open(truth_file) as f:
                            truth = json.load(f)
                        for name, extra in fits.items():
                            report = solve(binary_path(args), stations, setup,
                                           ("--camera", camera_yaml(tmp, truth["camera"]), *extra(rot, trans)))
                            e = error(report, truth)
                            errors[name].append(e)
                            if name == "default":
                                cov = np.array(report["uncertainty"]["covariance"])
                                inside += float(e @ np.linalg.solve(cov, e)) < CHI2_6_95
                                ratios += list(np.abs(e) / np.sqrt(np.diag(cov)))
                                estimated.append((report["noise"]["robot_rot_deg"], report["noise"]["robot_trans_mm"]))
                rms = {k: (math.degrees(math.sqrt(np.mean([np.sum(e[:3] ** 2) for e in v]))),
                           1e3 * math.sqrt(np.mean([np.sum(e[3:] ** 2) for e in v]))) for k, v in errors.items()}
                cell = lambda k: f"{rms[k][0]:.4f} / {rms[k][1]:.3f}"
                d, g = rms["default"], rms["given"]
                est = np.mean(np.array(estimated), axis=0)
                print(f"| {setup} | {label} | {n} | {cell('default')} | {cell('given')} | {cell('robot as exact')} | "
                      f"{cell('park (PnP poses)')} | {d[0] / g[0]:.2f} / {d[1] / g[1]:.2f} | "
                      f"{100 * inside / args.seeds:.0f} % | {np.median(ratios):.2f} | {est[0]:.3f}° / {est[1]:.3f} mm |",
                      flush=True)


def binary_path(args):
    return args.binary


def camera_yaml(folder, cam):
    """The renderer's camera as an OpenCV YAML file (the format `--camera` reads)."""
    path = os.path.join(folder, "camera.yml")
    k = [cam["fx"], 0.0, cam["cx"], 0.0, cam["fy"], cam["cy"], 0.0, 0.0, 1.0]
    with open(path, "w") as f:
        f.write("%YAML:1.0\n---\n")
        f.write(f"image_width: {cam['width']}\nimage_height: {cam['height']}\n")
        f.write("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ "
                + ", ".join(repr(v) for v in k) + " ]\n")
        f.write("distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ "
                + ", ".join(repr(float(v)) for v in cam["distortion"]) + " ]\n")
    return path


if __name__ == "__main__":
    main()
