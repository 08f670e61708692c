#!/usr/bin/env python3
"""Robots that cannot turn every way (issue 21), measured.

1. SCARA runs (`handeye.simulate(robot="scara")`: the tool points down and turns about the vertical
   only, the wrist's axis tilted from the shoulder's by 0° or 0.05°), both setups, 8, 15 and 30
   stations, the robot's noise dominating or the sensor's. Each run is solved as a user would
   (noise estimated) with the truth's height given (the board's, eye-in-hand; the camera's,
   eye-to-hand), by the same fit given the true noises and the same height (the reference), and
   with no height at all (`allow_undetermined=True`, the free part at 0). Reported: the RMS over
   runs of the five determined degrees of freedom (X's rotation, its translation across k) and of
   the whole translation, and their ratios to the reference's.
2. Gantry runs (`robot="gantry"`, no turn at all): the rotation, and with the truth's target
   position given the translation, against the reference.
3. Classification: every SCARA run above named `parallel-rotation-axes`, and general runs of the
   same sizes and noises (`robot="arm"`) named `general`, counted.
4. Pictures (`handeye simulate --robot scara --images`, the true camera given): the pixel-level
   fit with the height given, against the same fit given the true robot noise.

Needs numpy, scipy and the Python package built (pip install ./crates/handeye-py); for 4 the
command (cargo build --release). Usage:
python3 bench/low_dof.py [--runs 40] [--renders 6] [--binary target/release/handeye]
(--runs 0 or --renders 0 skips that part)
"""
import argparse
import json
import os
import subprocess
import tempfile

import numpy as np
from scipy.spatial.transform import Rotation

import handeye

NOISES = {
    "robot dominates (robot 0.1°/0.5 mm, sensor 0.02°/0.1 mm)": dict(
        rot_noise_deg=0.02, trans_noise_mm=0.1, robot_rot_noise_deg=0.1, robot_trans_noise_mm=0.5),
    "sensor dominates (sensor 0.1°/0.5 mm, robot 0.02°/0.1 mm)": dict(
        rot_noise_deg=0.1, trans_noise_mm=0.5, robot_rot_noise_deg=0.02, robot_trans_noise_mm=0.1),
}
TILTS = (0.0, 0.05)
SIZES = (8, 15, 30)


def rot_err_deg(a, b):
    return np.degrees(np.linalg.norm(Rotation.from_matrix(a[:3, :3].T @ b[:3, :3]).as_rotvec()))


def known(truth, setup):
    if setup == "eye-in-hand":
        return {"target_height": np.array(truth["target"]["matrix"])[2, 3]}
    return {"sensor_offset": np.array(truth["transform"]["matrix"])[2, 3]}


def given(noise):
    return dict(noise)


def errors(result, truth, setup):
    """(rotation error °, translation error across k mm, whole translation error mm)."""
    x, t = result.X, np.array(truth["transform"]["matrix"])
    k = np.array(result.motion_class.get("axis_gripper" if setup == "eye-in-hand" else "axis_base", [0, 0, 1.0]))
    d = x[:3, 3] - t[:3, 3]
    across = d - k * (k @ d)
    return rot_err_deg(x, t), np.linalg.norm(across) * 1e3, np.linalg.norm(d) * 1e3


def rms(values):
    return float(np.sqrt(np.mean(np.square(values))))


def scara_table(runs):
    print("## SCARA runs: RMS error over", runs, "runs per row (with the true height; ratio to the reference)\n")
    print("| setup | noise | tilt | stations | rotation ° (×ref) | across k mm (×ref) | whole mm (×ref) | no height: rotation ° / across k mm |")
    print("|---|---|---|---|---|---|---|---|")
    worst = {"rotation": 0.0, "across": 0.0, "whole": 0.0}
    named = total = 0
    for setup in ("eye-in-hand", "eye-to-hand"):
        for label, noise in NOISES.items():
            for tilt in TILTS:
                for n in SIZES:
                    ours, ref, free = [], [], []
                    for seed in range(runs):
                        robot, sensor, truth = handeye.simulate(n, setup=setup, seed=1000 + seed, robot="scara",
                                                                tilt_deg=tilt, **noise)
                        h = known(truth, setup)
                        r = handeye.solve(robot, sensor, setup=setup, **h)
                        total += 1
                        named += r.motion_class["class"] == "parallel-rotation-axes"
                        ours.append(errors(r, truth, setup))
                        ref.append(errors(handeye.solve(robot, sensor, setup=setup, **h, **given(noise)), truth, setup))
                        free.append(errors(handeye.solve(robot, sensor, setup=setup, allow_undetermined=True), truth,
                                           setup))
                    o, f, q = np.array(ours), np.array(ref), np.array(free)
                    ratio = [rms(o[:, i]) / rms(f[:, i]) for i in range(3)]
                    for key, value in zip(worst, ratio):
                        worst[key] = max(worst[key], value)
                    print(f"| {setup} | {label.split(' (')[0]} | {tilt}° | {n} | {rms(o[:, 0]):.4f} ({ratio[0]:.3f}) "
                          f"| {rms(o[:, 1]):.3f} ({ratio[1]:.3f}) | {rms(o[:, 2]):.3f} ({ratio[2]:.3f}) "
                          f"| {rms(q[:, 0]):.4f} / {rms(q[:, 1]):.3f} |")
    print(f"\nWorst ratio to the reference: rotation {worst['rotation']:.3f}, across k {worst['across']:.3f}, "
          f"whole {worst['whole']:.3f}. Named parallel-rotation-axes: {named} of {total}.\n")


def gantry_table(runs):
    print("## Gantry runs: RMS error over", runs, "runs per row (with the true target position)\n")
    print("| setup | noise | stations | rotation ° (×ref) | translation mm (×ref) |")
    print("|---|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        for label, noise in NOISES.items():
            for n in SIZES:
                ours, ref = [], []
                for seed in range(runs):
                    robot, sensor, truth = handeye.simulate(n, setup=setup, seed=2000 + seed, robot="gantry", **noise)
                    p = {"target_position": list(np.array(truth["target"]["matrix"])[:3, 3])}
                    ours.append(errors(handeye.solve(robot, sensor, setup=setup, **p), truth, setup))
                    ref.append(errors(handeye.solve(robot, sensor, setup=setup, **p, **given(noise)), truth, setup))
                o, f = np.array(ours), np.array(ref)
                print(f"| {setup} | {label.split(' (')[0]} | {n} | {rms(o[:, 0]):.4f} ({rms(o[:, 0]) / rms(f[:, 0]):.3f}) "
                      f"| {rms(o[:, 2]):.3f} ({rms(o[:, 2]) / rms(f[:, 2]):.3f}) |")
    print()


def classification(runs):
    general = 0
    total = 0
    for setup in ("eye-in-hand", "eye-to-hand"):
        for noise in NOISES.values():
            for n in SIZES:
                for seed in range(runs):
                    robot, sensor, _ = handeye.simulate(n, setup=setup, seed=3000 + seed, **noise)
                    r = handeye.solve(robot, sensor, setup=setup, allow_undetermined=True)
                    total += 1
                    general += r.motion_class["class"] == "general"
    print(f"## Classification of arm runs\n\nNamed general: {general} of {total} (same sizes and noises, "
          f"robot=\"arm\").\n")


def pictures(renders, binary):
    print("## Pictures: the pixel-level fit, SCARA, tilt 0.05°, 12 stations, robot 0.05°/0.2 mm\n")
    print("| setup | runs | rotation ° (×ref) | whole mm (×ref) |")
    print("|---|---|---|---|")
    camera = os.path.join(os.path.dirname(__file__), "..", "tests", "data", "recipes", "touch-test", "camera.yml")
    for setup in ("eye-in-hand", "eye-to-hand"):
        ours, ref = [], []
        for seed in range(renders):
            with tempfile.TemporaryDirectory() as d:
                csv, truth_file = os.path.join(d, "s.csv"), os.path.join(d, "t.json")
                subprocess.run([binary, "simulate", "--stations", "12", "--setup", setup, "--robot", "scara",
                                "--tilt-deg", "0.05", "--robot-rot-noise-deg", "0.05", "--robot-trans-noise-mm", "0.2",
                                "--seed", str(seed), "--out", csv, "--truth", truth_file, "--images",
                                os.path.join(d, "img"), "--target", "chessboard:9x6:0.025", "--camera", camera],
                               check=True, capture_output=True)
                truth = json.load(open(truth_file))
                (flag, value), = known(truth, setup).items()
                base = [binary, "solve", csv, "--setup", setup, "--target", "chessboard:9x6:0.025", "--camera", camera,
                        "--" + flag.replace("_", "-"), repr(float(value)), "--format", "json", "--no-cross-validation"]
                for out, extra in ((ours, []), (ref, ["--robot-rot-noise-deg", "0.05", "--robot-trans-noise-mm", "0.2"])):
                    got = json.loads(subprocess.run(base + extra, check=True, capture_output=True).stdout)
                    x, t = np.array(got["transform"]["matrix"]), np.array(truth["transform"]["matrix"])
                    out.append((rot_err_deg(x, t), np.linalg.norm(x[:3, 3] - t[:3, 3]) * 1e3))
        o, f = np.array(ours), np.array(ref)
        print(f"| {setup} | {renders} | {rms(o[:, 0]):.4f} ({rms(o[:, 0]) / rms(f[:, 0]):.3f}) "
              f"| {rms(o[:, 1]):.3f} ({rms(o[:, 1]) / rms(f[:, 1]):.3f}) |")
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--renders", type=int, default=6)
    parser.add_argument("--binary", default="target/release/handeye")
    args = parser.parse_args()
    if args.runs > 0:
        scara_table(args.runs)
        gantry_table(args.runs)
        classification(args.runs)
    if args.renders > 0:
        pictures(args.renders, args.binary)


if __name__ == "__main__":
    main()
