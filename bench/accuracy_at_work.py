#!/usr/bin/env python3
"""What an answer means at the work (issue 20), measured.

1. The `--at` ellipsoid: simulated runs (both setups, the robot's noise dominating or the sensor's),
   solved by `handeye.solve` as a user would (noise estimated) and by the same fit given the true
   noises; a fresh view of the board's origin (a recorded pose read again with the robot's noise, the
   point seen with the sensor's) predicted by `Result.predict`; the share of realised errors inside
   the 1σ and 2σ ellipsoids (a 3-D Gaussian's: 19.9 % and 73.9 %).
2. `handeye.compare`: two recordings of one cell (the same stations, fresh noise) called the same at
   3σ; and with X moved by 5σ (of both answers combined, at the working point), called moved.
3. Cross-validation against a leave-one-out computed here from `handeye.solve` and numpy: the largest
   difference per station, mm and degrees.
4. `handeye locate` on renders (`handeye simulate --images`, the true camera given): the share of
   corner coordinates within 2σ of the truth, and of corners inside the 1σ / 2σ ellipsoids.

Needs: numpy, scipy, and the Python package built (pip install ./crates/handeye-py); for 4, the
command (cargo build --release). Usage:
python3 bench/accuracy_at_work.py [--runs 1000] [--pairs 400] [--renders 6] [--binary target/release/handeye]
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
    "robot dominates (robot 0.1°/0.5 mm, sensor 0.03°/0.2 mm)": dict(
        rot_noise_deg=0.03, trans_noise_mm=0.2, robot_rot_noise_deg=0.1, robot_trans_noise_mm=0.5),
    "sensor dominates (sensor 0.2°/1 mm, robot 0.02°/0.1 mm)": dict(
        rot_noise_deg=0.2, trans_noise_mm=1.0, robot_rot_noise_deg=0.02, robot_trans_noise_mm=0.1),
}


def perturb(pose, rot_deg, trans_mm, rng):
    out = pose.copy()
    out[:3, :3] = Rotation.from_rotvec(rng.normal(0, np.radians(rot_deg), 3)).as_matrix() @ pose[:3, :3]
    out[:3, 3] = pose[:3, 3] + rng.normal(0, trans_mm * 1e-3, 3)
    return out


def exact_run(setup, seed, stations):
    robot, sensor, truth = handeye.simulate(stations, seed=seed, setup=setup)
    return robot, sensor, np.array(truth["transform"]["matrix"]), np.array(truth["target"]["matrix"])


def noisy(robot, sensor, noise, rng):
    r = np.array([perturb(p, noise["robot_rot_noise_deg"], noise["robot_trans_noise_mm"], rng) for p in robot])
    s = np.array([perturb(p, noise["rot_noise_deg"], noise["trans_noise_mm"], rng) for p in sensor])
    return r, s


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def coverage(setup, noise, runs, truth_given):
    inside1 = inside2 = 0
    for seed in range(runs):
        rng = np.random.default_rng(seed)
        robot, sensor, x, z = exact_run(setup, 1000 + seed, 15)
        r_noisy, s_noisy = noisy(robot, sensor, noise, rng)
        kwargs = dict(noise) if truth_given else {}
        result = handeye.solve(r_noisy, s_noisy, setup=setup, **kwargs)
        t6_true = robot[seed % 15]
        if setup == "eye-in-hand":
            q_true = z[:3, 3]
            p_true = (np.linalg.inv(t6_true @ x) @ np.append(q_true, 1))[:3]
        else:
            q_true = (t6_true @ np.append(z[:3, 3], 1))[:3]
            p_true = (np.linalg.inv(x) @ np.append(q_true, 1))[:3]
        t6_read = perturb(t6_true, noise["robot_rot_noise_deg"], noise["robot_trans_noise_mm"], rng)
        p_read = p_true + rng.normal(0, noise["trans_noise_mm"] * 1e-3, 3)
        pred = result.predict(p_read, base_T_gripper=t6_read)["points"][0]
        d = (q_true - np.array(pred["base_point"])) * 1e3
        m2 = d @ np.linalg.solve(np.array(pred["covariance_mm2"]), d)
        inside1 += m2 <= 1
        inside2 += m2 <= 4
    return inside1 / runs, inside2 / runs


def compare_rates(setup, noise, pairs):
    same = moved = 0
    for seed in range(pairs):
        rng = np.random.default_rng(10_000 + seed)
        robot, sensor, x, z = exact_run(setup, 500 + seed, 15)
        a = handeye.solve(*noisy(robot, sensor, noise, rng), setup=setup)
        b = handeye.solve(*noisy(robot, sensor, noise, rng), setup=setup)
        same += handeye.compare(a, b)["verdict"] == "same"
        # X moved by 5σ along a random direction, σ that of both answers at the working point.
        point = np.array(a.prediction["points"][0]["sensor_point"])
        e = rng.normal(size=3)
        e /= np.linalg.norm(e)
        cov = np.array(a.uncertainty["covariance"])
        r = a.X[:3, :3]
        j = np.hstack([-skew(r @ point), np.eye(3)])
        sigma = np.sqrt(e @ (j @ (2 * cov) @ j.T) @ e)
        x_moved = x.copy()
        x_moved[:3, 3] += e * 5 * sigma
        t6 = robot if setup == "eye-in-hand" else np.linalg.inv(robot)
        sensor_moved = np.array([np.linalg.inv(x_moved) @ np.linalg.inv(t) @ z for t in t6])
        c = handeye.solve(*noisy(robot, sensor_moved, noise, rng), setup=setup)
        moved += handeye.compare(a, c, at=point)["verdict"] == "moved"
    return same / pairs, moved / pairs


def cross_validation_difference(setup, seeds):
    worst_mm = worst_deg = 0.0
    for seed in range(seeds):
        robot, sensor, _ = handeye.simulate(14, seed=seed, setup=setup, rot_noise_deg=0.1, trans_noise_mm=0.5,
                                            robot_rot_noise_deg=0.05, robot_trans_noise_mm=0.3)
        cv = handeye.solve(robot, sensor, setup=setup).cross_validation
        for i, got in enumerate(cv["stations"]):
            keep = [k for k in range(len(robot)) if k != i]
            r = handeye.solve(robot[keep], sensor[keep], setup=setup)
            t6_inverse = np.linalg.inv(robot[i]) if setup == "eye-in-hand" else robot[i]
            predicted = np.linalg.inv(r.X) @ t6_inverse @ r.target
            mm = np.linalg.norm(predicted[:3, 3] - sensor[i][:3, 3]) * 1e3
            rel = predicted[:3, :3].T @ sensor[i][:3, :3]
            deg = np.degrees(np.arccos(np.clip((np.trace(rel) - 1) / 2, -1, 1)))
            worst_mm = max(worst_mm, abs(got["translation_mm"] - mm))
            worst_deg = max(worst_deg, abs(got["rotation_deg"] - deg))
    return worst_mm, worst_deg


def opencv_camera(path, camera):
    d = ", ".join(repr(v) for v in camera["distortion"])
    with open(path, "w") as f:
        f.write(f"%YAML:1.0\n---\nimage_width: {camera['width']}\nimage_height: {camera['height']}\n"
                f"camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ {camera['fx']}, 0., "
                f"{camera['cx']}, 0., {camera['fy']}, {camera['cy']}, 0., 0., 1. ]\n"
                f"distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ {d} ]\n")


def locate_rates(binary, setup, seeds, board="chessboard:9x6:0.025"):
    axis_in = axis_n = in1 = in2 = corners = 0
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(seeds):
            csv, truth_path = os.path.join(tmp, f"{seed}.csv"), os.path.join(tmp, f"{seed}.json")
            subprocess.run([binary, "simulate", "--stations", "10", "--seed", str(seed), "--setup", setup,
                            "--target", board, "--images", os.path.join(tmp, str(seed)), "--out", csv,
                            "--truth", truth_path], check=True, capture_output=True)
            truth = json.load(open(truth_path))
            camera = os.path.join(tmp, f"{seed}.yml")
            opencv_camera(camera, truth["camera"])
            out = subprocess.run([binary, "solve", csv, "--setup", setup, "--target", board, "--camera", camera,
                                  "--format", "json", "--no-cross-validation"], check=True, capture_output=True)
            calibration = os.path.join(tmp, f"{seed}.cal.json")
            open(calibration, "wb").write(out.stdout)
            z = np.array(truth["target"]["matrix"])
            rows = [l.strip().split(",") for l in open(csv) if l.strip() and not l.startswith(("#", "robot_"))]
            for row in rows:
                pose = np.eye(4)
                pose[:3, 3] = [float(v) for v in row[:3]]
                w, x, y, q = (float(v) for v in row[3:7])
                pose[:3, :3] = Rotation.from_quat([x, y, q, w]).as_matrix()
                got = subprocess.run([binary, "locate", calibration, "--image", os.path.join(tmp, row[7]),
                                      "--robot-pose", " ".join(row[:7]), "--target", board, "--camera", camera,
                                      "--format", "json"], capture_output=True, text=True)
                if got.returncode != 0:
                    continue
                base_t_target = z if setup == "eye-in-hand" else pose @ z
                for c in json.loads(got.stdout)["corners"]:
                    want = (base_t_target @ np.append(c["target_point"], 1))[:3]
                    p = c["prediction"]
                    d = (np.array(p["base_point"]) - want) * 1e3
                    cov = np.array(p["covariance_mm2"])
                    axis_in += int(np.sum(np.abs(d) <= 2 * np.sqrt(np.diag(cov))))
                    axis_n += 3
                    m2 = d @ np.linalg.solve(cov, d)
                    in1 += m2 <= 1
                    in2 += m2 <= 4
                    corners += 1
    return axis_in / max(axis_n, 1), in1 / max(corners, 1), in2 / max(corners, 1), corners


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--pairs", type=int, default=400)
    parser.add_argument("--cv-seeds", type=int, default=5)
    parser.add_argument("--renders", type=int, default=6)
    parser.add_argument("--binary", default="target/release/handeye")
    args = parser.parse_args()
    print(f"1. The --at ellipsoid: {args.runs} runs a row, 15 stations; share of realised errors inside "
          f"(Gaussian: 19.9 % / 73.9 %).\n")
    print("| setup | noise | fit | inside 1σ | inside 2σ |")
    print("|---|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        for label, noise in NOISES.items():
            for truth_given in (False, True):
                f1, f2 = coverage(setup, noise, args.runs, truth_given)
                fit = "given the true noises" if truth_given else "noise estimated (default)"
                print(f"| {setup} | {label} | {fit} | {100 * f1:.1f} % | {100 * f2:.1f} % |", flush=True)
    print(f"\n2. compare at 3σ: {args.pairs} pairs a row, 15 stations.\n")
    print("| setup | noise | same truth: 'same' | X moved by 5σ: 'moved' |")
    print("|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        for label, noise in NOISES.items():
            same, moved = compare_rates(setup, noise, args.pairs)
            print(f"| {setup} | {label} | {100 * same:.1f} % | {100 * moved:.1f} % |", flush=True)
    print(f"\n3. Cross-validation against leave-one-out in numpy ({args.cv_seeds} runs of 14 stations a setup): "
          f"largest difference.\n")
    for setup in ("eye-in-hand", "eye-to-hand"):
        mm, deg = cross_validation_difference(setup, args.cv_seeds)
        print(f"- {setup}: {mm:.2e} mm, {deg:.2e}°")
    if os.path.exists(args.binary):
        print(f"\n4. locate on renders ({args.renders} runs of 10 pictures a setup, 640×480, true camera).\n")
        print("| setup | corners | coordinates within 2σ | corners inside 1σ | inside 2σ |")
        print("|---|---|---|---|---|")
        for setup in ("eye-in-hand", "eye-to-hand"):
            axis, in1, in2, n = locate_rates(args.binary, setup, args.renders)
            print(f"| {setup} | {n} | {100 * axis:.1f} % | {100 * in1:.1f} % | {100 * in2:.1f} % |", flush=True)
    else:
        print(f"\n4. skipped: no {args.binary} (cargo build --release)")


if __name__ == "__main__":
    main()
