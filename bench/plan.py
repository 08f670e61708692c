#!/usr/bin/env python3
"""Planned recordings (issue 22), measured against the stations users pick today.

Two cells: a UR5e with the camera on its wrist and the board on the table (eye-in-hand), and a
Panda holding the board with the camera standing 1.2 m away (eye-to-hand), both with `handeye
plan`'s default rough X and board pose. Each run's truth is the rough guess moved by 2° and 10 mm
(X) and 2° and 10 mm (the board), so the planner plans with what a user knows, not the truth.

Three ways to choose 10 stations, each rendered (`handeye simulate --plan`, the true X and board)
and solved from the pictures (`handeye solve --target --camera`) as a user would, noise estimated:
- plan: `handeye plan --stations 10`, told the expected pixel and robot noise;
- around start: what users' tools do, the start view (the board 0.5 m straight in front of the
  camera) turned by up to ±25° about each tool axis and moved by up to ±10 cm along each base axis,
  uniformly, each kept only if reachable (`handeye ik`) and the whole board in view (OpenCV's
  projectPoints, 8 px margin), redrawn otherwise;
- random views: the board anywhere the planner's own rules allow (depth from where it fits to where
  a square spans 12 px, up to 45° of tilt, any roll), drawn here independently with numpy, kept if
  reachable and in view.
Reported: RMS over seeds of X's rotation and translation errors against the truth, and the ratios.
Each regime also solves the plan's pictures given the true robot noise (the reference fit).

Predicted against simulated: the plan of one seed re-rendered with --repeats noise seeds; its
predicted 1σ (root-sum-square over the axes) against the RMS of the translation error.

Needs numpy, scipy, opencv-python and the command (cargo build --release). Usage:
python3 bench/plan.py [--seeds 20] [--repeats 30] [--binary target/release/handeye]
"""
import argparse
import json
import os
import subprocess
import tempfile

import cv2
import numpy as np
from scipy.spatial.transform import Rotation

HERE = os.path.dirname(os.path.abspath(__file__))
CAMERA = os.path.join(HERE, "..", "tests", "data", "recipes", "touch-test", "camera.yml")
K = np.array([[610.0, 0, 320.0], [0, 610.0, 240.0], [0, 0, 1]])
DIST = np.array([-0.12, 0.03, 0.0, 0.0, 0.0])
W, H = 640, 480
TARGET = "chessboard:9x6:0.025"
SQUARE = 0.025
CORNERS = np.array([[c * SQUARE, r * SQUARE, 0.0] for r in range(6) for c in range(9)])
CENTRE = CORNERS.mean(axis=0)
CELLS = [("ur5e", "eye-in-hand"), ("panda", "eye-to-hand")]
REGIMES = {
    # The robot's noise dominates: a real arm's 0.1° and 0.5 mm against the renderer's sharp corners.
    "robot dominates (robot 0.1°/0.5 mm)": dict(robot_rot=0.1, robot_trans=0.5, image_noise=2.0, blur=0.7),
    # The pictures' noise dominates: noisy, blurred pictures and a robot of 0.01°/0.05 mm.
    "sensor dominates (robot 0.01°/0.05 mm, noisy pictures)": dict(
        robot_rot=0.01, robot_trans=0.05, image_noise=25.0, blur=1.5),
}


def run(args, check=True):
    p = subprocess.run(args, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}: {p.stderr}")
    return p


def pose_words(m):
    q = Rotation.from_matrix(m[:3, :3]).as_quat()  # x y z w
    return " ".join(f"{v:.9f}" for v in [*m[:3, 3], q[3], q[0], q[1], q[2]])


def matrix(t, rotvec):
    m = np.eye(4)
    m[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    m[:3, 3] = t
    return m


def inv(m):
    r = np.eye(4)
    r[:3, :3] = m[:3, :3].T
    r[:3, 3] = -m[:3, :3].T @ m[:3, 3]
    return r


def moved(m, rotvec, shift):
    r = np.eye(4)
    r[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix() @ m[:3, :3]
    r[:3, 3] = m[:3, 3] + shift
    return r


def robot_pose(setup, x, board, obj):
    """base_T_gripper at which the camera sees the board at obj (sensor_T_target)."""
    if setup == "eye-in-hand":
        return board @ inv(obj) @ inv(x)
    return x @ obj @ inv(board)


def sensor_pose(setup, x, board, t):
    if setup == "eye-in-hand":
        return inv(t @ x) @ board
    return inv(x) @ t @ board


def in_view(obj, margin=8.0):
    pc = (obj[:3, :3] @ CORNERS.T).T + obj[:3, 3]
    if np.any(pc[:, 2] <= 0.05):
        return False
    px, _ = cv2.projectPoints(CORNERS, cv2.Rodrigues(obj[:3, :3])[0], obj[:3, 3], K, DIST)
    px = px.reshape(-1, 2)
    return bool(np.all((px[:, 0] >= margin) & (px[:, 1] >= margin) & (px[:, 0] <= W - 1 - margin)
                       & (px[:, 1] <= H - 1 - margin)))


def reachable(binary, model, t, tmp):
    path = os.path.join(tmp, "one.csv")
    q = Rotation.from_matrix(t[:3, :3]).as_quat()
    with open(path, "w") as f:
        f.write("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n")
        f.write(",".join(str(v) for v in [*t[:3, 3], q[3], q[0], q[1], q[2]]) + "\n")
    return run([binary, "ik", path, "--robot-model", model], check=False).returncode == 0


def write_poses(path, poses):
    with open(path, "w") as f:
        f.write("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n")
        for t in poses:
            q = Rotation.from_matrix(t[:3, :3]).as_quat()
            f.write(",".join(str(v) for v in [*t[:3, 3], q[3], q[0], q[1], q[2]]) + "\n")


def start_view(depth):
    """The board `depth` straight in front of the camera, squarely facing it."""
    obj = np.eye(4)
    obj[:3, 3] = np.array([0, 0, depth]) - CENTRE
    return obj


def around_start(binary, model, setup, x, board, rng, tmp, n=10):
    # The start: the board squarely in front of the camera, at the nearest depth from 0.5 m on
    # that the robot reaches, as an operator would jog it.
    start = None
    for depth in np.arange(0.5, 1.3, 0.05):
        t = robot_pose(setup, x, board, start_view(depth))
        if reachable(binary, model, t, tmp):
            start = t
            break
    if start is None:
        return []
    poses = []
    for _ in range(3000):
        if len(poses) == n:
            break
        d = rng.uniform(-np.radians(25), np.radians(25), size=3)
        t = np.eye(4)
        t[:3, :3] = start[:3, :3] @ Rotation.from_euler("xyz", d).as_matrix()
        t[:3, 3] = start[:3, 3] + rng.uniform(-0.1, 0.1, size=3)
        if in_view(sensor_pose(setup, x, board, t)) and reachable(binary, model, t, tmp):
            poses.append(t)
    return poses


def random_views(binary, model, setup, x, board, rng, tmp, n=10):
    f = 610.0
    fits = 0.6 * f * np.hypot(10 * SQUARE, 7 * SQUARE) / (H - 16)
    small = f * SQUARE / 12.0
    poses = []
    for _ in range(5000):
        if len(poses) == n:
            break
        depth = rng.uniform(fits, small)
        px = np.array([320 + (rng.random() - 0.5) * 0.5 * W, 240 + (rng.random() - 0.5) * 0.5 * H])
        ray = cv2.undistortPoints(px.reshape(1, 1, 2), K, DIST).reshape(2)
        centre = np.array([ray[0], ray[1], 1.0]) * depth
        sight = centre / np.linalg.norm(centre)
        tilt = np.arccos(1 - rng.random() * (1 - np.cos(np.radians(45))))
        # A normal within `tilt` of the line of sight, any azimuth; any roll about it.
        perp = np.cross(sight, rng.normal(size=3))
        perp /= np.linalg.norm(perp)
        normal = Rotation.from_rotvec(perp * tilt).apply(sight)
        z = normal
        xa = np.cross(rng.normal(size=3), z)
        xa /= np.linalg.norm(xa)
        r = np.column_stack([xa, np.cross(z, xa), z])
        obj = np.eye(4)
        obj[:3, :3] = r
        obj[:3, 3] = centre - r @ CENTRE
        t = robot_pose(setup, x, board, obj)
        if in_view(obj) and reachable(binary, model, t, tmp):
            poses.append(t)
    return poses


def render_and_solve(binary, setup, poses_csv, truth, regime, seed, tmp, name, given=False):
    x, board = truth
    d = os.path.join(tmp, name)
    rec = os.path.join(tmp, name + ".csv")
    run([binary, "simulate", "--plan", poses_csv, "--setup", setup, "--x", pose_words(x), "--board-pose",
         pose_words(board), "--images", d, "--out", rec, "--camera", CAMERA, "--target", TARGET,
         "--robot-rot-noise-deg", str(regime["robot_rot"]), "--robot-trans-noise-mm", str(regime["robot_trans"]),
         "--image-noise", str(regime["image_noise"]), "--blur-px", str(regime["blur"]), "--seed", str(seed),
         "--force"])
    cmd = [binary, "solve", rec, "--setup", setup, "--target", TARGET, "--camera", CAMERA, "--format", "json"]
    if given:
        cmd += ["--robot-rot-noise-deg", str(regime["robot_rot"]), "--robot-trans-noise-mm", str(regime["robot_trans"])]
    p = run(cmd, check=False)
    if p.returncode not in (0,):
        return None
    d = json.loads(p.stdout)
    m = np.array(d["transform"]["matrix"])
    rot = np.degrees(np.linalg.norm(Rotation.from_matrix(m[:3, :3].T @ x[:3, :3]).as_rotvec()))
    trans = np.linalg.norm(m[:3, 3] - x[:3, 3]) * 1e3
    return rot, trans, d


def rms(v):
    v = [e for e in v if e is not None]
    return float(np.sqrt(np.mean(np.square(v)))) if v else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--cells", default="ur5e,panda", help="which cells: ur5e, panda")
    ap.add_argument("--binary", default=os.path.join(HERE, "..", "target", "release", "handeye"))
    a = ap.parse_args()
    binary = os.path.abspath(a.binary)
    with tempfile.TemporaryDirectory() as tmp:
        cells = [c for c in CELLS if c[0] in a.cells.split(",")]
        for model, setup in cells:
            for regime_name, regime in REGIMES.items():
                errs = {"plan": [], "plan, true noise given": [], "around start": [], "random views": []}
                detected, asked, pixel_noise = 0, 0, None
                for seed in range(1, a.seeds + 1):
                    rng = np.random.default_rng(seed)
                    base = [binary, "plan", "--robot-model", model, "--setup", setup, "--target", TARGET,
                            "--camera", CAMERA, "--stations", "10", "--seed", str(seed), "--format", "json",
                            "--robot-rot-noise-deg", str(regime["robot_rot"]),
                            "--robot-trans-noise-mm", str(regime["robot_trans"])]
                    if pixel_noise is None:
                        # A pilot run tells the corner noise this renderer gives, as a user knows
                        # their detector's.
                        probe = json.loads(run(base).stdout)
                        rough = (np.array(probe["x"]["matrix"]), np.array(probe["board_pose"]["matrix"]))
                        pilot = os.path.join(tmp, "pilot_plan.csv")
                        run(base + ["--out", pilot, "--force"])
                        _, _, d = render_and_solve(binary, setup, pilot, rough, regime, 999, tmp, "pilot")
                        pixel_noise = d["pixel_noise"]["px"]
                    plan_csv = os.path.join(tmp, "plan.csv")
                    doc = json.loads(run(base + ["--pixel-noise", f"{pixel_noise:.4f}", "--out", plan_csv,
                                                 "--force"]).stdout)
                    x0, b0 = np.array(doc["x"]["matrix"]), np.array(doc["board_pose"]["matrix"])
                    truth = (moved(x0, rng.normal(size=3) / np.sqrt(3) * np.radians(2), rng.normal(size=3) / np.sqrt(3) * 0.01),
                             moved(b0, rng.normal(size=3) / np.sqrt(3) * np.radians(2), rng.normal(size=3) / np.sqrt(3) * 0.01))
                    r = render_and_solve(binary, setup, plan_csv, truth, regime, seed, tmp, "plan")
                    errs["plan"].append(r[:2] if r else None)
                    if r:
                        detected += sum(1 for i in r[2]["images"] if i["detected"] and i["corners"] == 54)
                    asked += 10
                    g = render_and_solve(binary, setup, plan_csv, truth, regime, seed, tmp, "plan_given", given=True)
                    errs["plan, true noise given"].append(g[:2] if g else None)
                    for name, chooser in [("around start", around_start), ("random views", random_views)]:
                        poses = chooser(binary, model, setup, x0, b0, rng, tmp)
                        path = os.path.join(tmp, name.replace(" ", "_") + ".csv")
                        write_poses(path, poses)
                        r = render_and_solve(binary, setup, path, truth, regime, seed, tmp, name.replace(" ", "_"))
                        errs[name].append(r[:2] if r else None)
                print(f"\n{model} {setup}, {regime_name}, {a.seeds} seeds, corner noise {pixel_noise:.3f} px; "
                      f"planned pictures with the whole board found: {detected} of {asked}")
                base_r = rms([e[0] for e in errs["plan"] if e])
                base_t = rms([e[1] for e in errs["plan"] if e])
                for name, e in errs.items():
                    ok = [v for v in e if v]
                    rr, tt = rms([v[0] for v in ok]), rms([v[1] for v in ok])
                    print(f"  {name:24s} rotation {rr:.4f}° ({rr / base_r:.2f}× plan)  translation {tt:.3f} mm "
                          f"({tt / base_t:.2f}× plan)  solved {len(ok)}/{len(e)}")
        # Predicted against simulated: one plan, many noise draws.
        for model, setup in cells if a.repeats else []:
            regime = REGIMES["robot dominates (robot 0.1°/0.5 mm)"]
            base = [binary, "plan", "--robot-model", model, "--setup", setup, "--target", TARGET, "--camera", CAMERA,
                    "--stations", "10", "--seed", "1", "--format", "json", "--pixel-noise", "0.03",
                    "--robot-rot-noise-deg", str(regime["robot_rot"]), "--robot-trans-noise-mm",
                    str(regime["robot_trans"])]
            plan_csv = os.path.join(tmp, "fixed.csv")
            doc = json.loads(run(base + ["--out", plan_csv, "--force"]).stdout)
            truth = (np.array(doc["x"]["matrix"]), np.array(doc["board_pose"]["matrix"]))
            t_err, r_err = [], []
            for s in range(1, a.repeats + 1):
                r = render_and_solve(binary, setup, plan_csv, truth, regime, 1000 + s, tmp, "rep", given=True)
                if r:
                    r_err.append(r[0])
                    t_err.append(r[1])
            p = doc["predicted"]
            print(f"\n{model} {setup}: predicted 1σ {p['translation_mm']:.3f} mm / {p['rotation_deg']:.4f}°; "
                  f"simulated RMS {rms(t_err):.3f} mm / {rms(r_err):.4f}° over {len(t_err)} renders "
                  f"(ratio {p['translation_mm'] / rms(t_err):.2f} / {p['rotation_deg'] / rms(r_err):.2f})")


if __name__ == "__main__":
    main()
