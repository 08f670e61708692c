#!/usr/bin/env python3
"""A long recording as a robot cell makes it (issue 23): MINUTES of stop-and-go eye-in-hand motion with
640 × 480 mono8 pictures at 30 Hz and tf at 500 Hz (base_link → flange dynamic, flange → tool0 static),
camera stamps OFFSET s behind the robot's clock, written as rosbag2 MCAP (or sqlite3, or a ROS 1 bag)
by an independent writer (Python's rosbags). Then `handeye bag` on one core (taskset -c 0) under
/usr/bin/time -v: wall time and peak memory, every stop found, the offset's error; then `handeye
solve` on what it wrote, X's error against the truth.

Two noise cases: the sensor's alone (1 grey level on the pictures), and the robot's dominating: its
reported pose off the true one by ROBOT_DEG / ROBOT_MM per axis (a different error at each stop,
constant while it stands, as a controller's kinematic error is). The robot-noise case is solved twice:
as a user would (the robot noise estimated), and given the true robot noise.

Pictures are the board warped by its homography (cv2.warpPerspective of a finely printed texture),
so that 18,000 frames take a minute to make.

Needs: numpy, scipy, opencv-python-headless, rosbags (pip). Build first: cargo build --release.
Usage: python3 bench/bag.py [--minutes 10] [--storage mcap|sqlite3|ros1] [--keep DIR [--reuse]]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import tempfile
import time

import cv2
import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from scipy.spatial.transform import Rotation, Slerp

W, H = 640, 480
K = np.array([[600.0, 0, 320], [0, 600, 240], [0, 0, 1]])
COLS, ROWS, SQUARE = 9, 6, 0.025
TARGET = f"chessboard:{COLS}x{ROWS}:{SQUARE}"
STOP_S, MOVE_S, TF_HZ, CAM_HZ = 2.0, 3.0, 500.0, 30.0
X = np.eye(4)
X[:3, :3] = Rotation.from_rotvec([0.05, -0.1, 1.2]).as_matrix()
X[:3, 3] = [0.03, -0.06, 0.08]
BASE_T_TARGET = np.eye(4)
BASE_T_TARGET[:3, :3] = Rotation.from_rotvec([0, 0, 0.3]).as_matrix()
BASE_T_TARGET[:3, 3] = [0.6, 0.1, 0.0]
FLANGE_T_TOOL0 = np.eye(4)
FLANGE_T_TOOL0[:3, 3] = [0, 0, 0.02]
PX_PER_M = 4000.0  # the texture: 4 pixels a millimetre
START_NS = 1_760_000_000 * 10**9


def texture():
    """The board as printed, one square beyond the corners, a white margin of half a square."""
    lo = -1.5 * SQUARE
    size = ((COLS + 0.5) * SQUARE - lo, (ROWS + 0.5) * SQUARE - lo)
    w, h = int(size[0] * PX_PER_M), int(size[1] * PX_PER_M)
    x = (np.arange(w) + 0.5) / PX_PER_M + lo
    y = (np.arange(h) + 0.5) / PX_PER_M + lo
    i = np.floor(x / SQUARE).astype(int) + 1
    j = np.floor(y / SQUARE).astype(int) + 1
    board = ((i[None, :] >= 0) & (i[None, :] <= COLS)) & ((j[:, None] >= 0) & (j[:, None] <= ROWS))
    dark = (i[None, :] + j[:, None]) % 2 == 0
    img = np.where(board & dark, 20, 235).astype(np.uint8)
    # The camera sees a square millimetre as about a pixel: smoothed so that the warp does not alias.
    return cv2.GaussianBlur(img, (0, 0), 1.5), lo


def render(tex, lo, sensor_T_target, rng):
    # Texture pixel (u, v) is board point (lo + u / s, lo + v / s, 0).
    s = PX_PER_M
    board_from_tex = np.array([[1 / s, 0, lo], [0, 1 / s, lo], [0, 0, 1]])
    r, t = sensor_T_target[:3, :3], sensor_T_target[:3, 3]
    h = K @ np.column_stack([r[:, 0], r[:, 1], t]) @ board_from_tex
    img = cv2.warpPerspective(tex, h, (W, H), flags=cv2.INTER_LINEAR, borderValue=110)
    noisy = img.astype(np.float32) + rng.normal(0, 1.0, img.shape).astype(np.float32)
    return np.clip(noisy + 0.5, 0, 255).astype(np.uint8)


def stops(n, rng):
    """Robot poses where the camera sees the whole board from 0.45–0.65 m, tilted up to 25°."""
    centre = np.array([(COLS - 1) / 2 * SQUARE, (ROWS - 1) / 2 * SQUARE, 0])
    out = []
    while len(out) < n:
        tilt = rng.uniform(-0.45, 0.45, 2)
        r = Rotation.from_rotvec([tilt[0], tilt[1], 0]) * Rotation.from_rotvec([0, 0, rng.uniform(-0.8, 0.8)])
        s = np.eye(4)
        s[:3, :3] = r.as_matrix()
        s[:3, 3] = -(r.as_matrix() @ centre) + [*rng.uniform(-0.03, 0.03, 2), rng.uniform(0.45, 0.65)]
        corners = np.array([[x * SQUARE, y * SQUARE, 0, 1] for x in (-1, COLS) for y in (-1, ROWS)])
        p = (K @ (s @ corners.T)[:3]).T
        uv = p[:, :2] / p[:, 2:]
        if np.all((uv > 20) & (uv < [W - 20, H - 20])):
            out.append(BASE_T_TARGET @ np.linalg.inv(s) @ np.linalg.inv(X))
    return out


def blend(a, b, s):
    out = np.eye(4)
    out[:3, :3] = Slerp([0, 1], Rotation.from_matrix([a[:3, :3], b[:3, :3]]))(s).as_matrix()
    out[:3, 3] = (1 - s) * a[:3, 3] + s * b[:3, 3]
    return out


def at(poses, t):
    """The pose at time t: still in each stop, smoothly (zero speed at both ends) between."""
    cycle = STOP_S + MOVE_S
    i = min(int(t // cycle), len(poses) - 1)
    u = t - i * cycle
    if u <= STOP_S or i == len(poses) - 1:
        return poses[i]
    s = (u - STOP_S) / MOVE_S
    return blend(poses[i], poses[i + 1], s * s * (3 - 2 * s))


def perturbed(m, deg, mm, rng):
    d = np.eye(4)
    d[:3, :3] = Rotation.from_rotvec(np.radians(rng.normal(0, deg, 3))).as_matrix()
    d[:3, 3] = rng.normal(0, mm * 1e-3, 3)
    return m @ d


def write(path, storage, minutes, offset, robot_deg, robot_mm, seed):
    rng = np.random.default_rng(seed)
    n = int(minutes * 60 / (STOP_S + MOVE_S))
    true = stops(n, rng)
    reported = [perturbed(m, robot_deg, robot_mm, rng) for m in true]
    duration = (STOP_S + MOVE_S) * (n - 1) + STOP_S
    ros1 = storage == "ros1"
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_JAZZY)
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    T = ts.types
    ser = ts.serialize_ros1 if ros1 else ts.serialize_cdr
    start = START_NS

    def header(ns, frame):
        t = T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)
        return T["std_msgs/msg/Header"](seq=0, stamp=t, frame_id=frame) if ros1 else T["std_msgs/msg/Header"](
            stamp=t, frame_id=frame)

    def tf(ns, parent, child, m):
        x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
        return T["tf2_msgs/msg/TFMessage"](transforms=[T["geometry_msgs/msg/TransformStamped"](
            header=header(ns, parent), child_frame_id=child, transform=T["geometry_msgs/msg/Transform"](
                translation=T["geometry_msgs/msg/Vector3"](x=m[0, 3], y=m[1, 3], z=m[2, 3]),
                rotation=T["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)))])

    if ros1:
        w = Writer1(path)
    else:
        w = Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3)
    tex, lo = texture()
    gripper_T_flange = np.linalg.inv(FLANGE_T_TOOL0)
    frames = 0
    with w:
        c_tf = w.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=ts)
        c_static = w.add_connection("/tf_static", "tf2_msgs/msg/TFMessage", typestore=ts)
        c_info = w.add_connection("/camera/camera_info", "sensor_msgs/msg/CameraInfo", typestore=ts)
        c_img = w.add_connection("/camera/image_raw", "sensor_msgs/msg/Image", typestore=ts)
        w.write(c_static, start, ser(tf(start, "flange", "tool0", FLANGE_T_TOOL0), "tf2_msgs/msg/TFMessage"))
        roi = T["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0, do_rectify=False)
        m = dict(D=np.zeros(5), K=K.ravel(), R=np.eye(3).ravel(),
                 P=np.array([600.0, 0, 320, 0, 0, 600, 240, 0, 0, 0, 1, 0]))
        info = T["sensor_msgs/msg/CameraInfo"](header=header(start, "camera_optical_frame"), height=H, width=W,
                                               distortion_model="plumb_bob", binning_x=0, binning_y=0, roi=roi,
                                               **(m if ros1 else {k.lower(): v for k, v in m.items()}))
        info_bytes = ser(info, "sensor_msgs/msg/CameraInfo")
        next_tf, next_info, k = 0, 0.0, 0
        while True:
            cam_t = k / CAM_HZ + offset  # robot time of the camera's k-th frame
            if next_tf / TF_HZ > duration and cam_t > duration:
                break
            if next_tf / TF_HZ <= cam_t or cam_t > duration:
                t = next_tf / TF_HZ
                ns = start + round(t * 1e9)
                w.write(c_tf, ns, ser(tf(ns, "base_link", "flange", at(reported, t) @ gripper_T_flange),
                                      "tf2_msgs/msg/TFMessage"))
                if t >= next_info:
                    w.write(c_info, ns, info_bytes)
                    next_info += 1.0
                next_tf += 1
                continue
            if cam_t >= 0:
                seen = np.linalg.inv(X) @ np.linalg.inv(at(true, cam_t)) @ BASE_T_TARGET
                stamp = start + round(k / CAM_HZ * 1e9)
                img = T["sensor_msgs/msg/Image"](header=header(stamp, "camera_optical_frame"), height=H, width=W,
                                                 encoding="mono8", is_bigendian=0, step=W,
                                                 data=render(tex, lo, seen, rng).ravel())
                w.write(c_img, start + round(cam_t * 1e9) + 8_000_000, ser(img, "sensor_msgs/msg/Image"))
                frames += 1
            k += 1
    return n, frames, duration, start


def measured(cmd):
    """Runs cmd on one core under /usr/bin/time -v: (stdout, wall s, peak RSS MB)."""
    out = subprocess.run(["taskset", "-c", "0", "/usr/bin/time", "-v", *cmd], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-3000:])
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", out.stderr)
    seconds = float(wall.group(3)) + 60 * float(wall.group(2)) + 3600 * float(wall.group(1) or 0)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", out.stderr).group(1)) / 1024
    return out.stdout, seconds, rss


def solve(binary, out, extra=()):
    r = subprocess.run([binary, "solve", os.path.join(out, "stations.csv"), "--target", TARGET, "--camera",
                        os.path.join(out, "camera.yaml"), "--format", "json", *extra], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    rep = json.loads(r.stdout)
    x = np.array(rep["transform"]["matrix"])
    err_mm = np.linalg.norm(x[:3, 3] - X[:3, 3]) * 1e3
    err_deg = np.degrees(Rotation.from_matrix(x[:3, :3].T @ X[:3, :3]).magnitude())
    sigma = rep.get("uncertainty", {}) or {}
    return err_mm, err_deg, sigma.get("translation_mm_1sigma"), sigma.get("rotation_deg_1sigma")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--storage", default="mcap", choices=["mcap", "sqlite3", "ros1"])
    ap.add_argument("--offset", type=float, default=0.031)
    ap.add_argument("--robot-deg", type=float, default=0.1)
    ap.add_argument("--robot-mm", type=float, default=0.5)
    ap.add_argument("--binary", default="target/release/handeye")
    ap.add_argument("--keep", help="write the bags here and keep them")
    ap.add_argument("--reuse", action="store_true", help="with --keep: measure the bags already there")
    args = ap.parse_args()
    root = args.keep or tempfile.mkdtemp()
    os.makedirs(root, exist_ok=True)
    try:
        for case, deg, mm in [("sensor noise only", 0.0, 0.0), ("robot noise dominates", args.robot_deg, args.robot_mm)]:
            name = os.path.join(root, f"rec-{deg}-{mm}" + (".bag" if args.storage == "ros1" else ""))
            n = int(args.minutes * 60 / (STOP_S + MOVE_S))
            start = START_NS
            if args.reuse and os.path.exists(name):
                frames, written = None, 0.0
            else:
                if os.path.exists(name):
                    shutil.rmtree(name) if os.path.isdir(name) else os.remove(name)
                t0 = time.time()
                n, frames, duration, start = write(name, args.storage, args.minutes, args.offset, deg, mm, seed=5)
                written = time.time() - t0
            size = sum(os.path.getsize(os.path.join(dp, f)) for dp, _, fs in os.walk(name) for f in fs) \
                if os.path.isdir(name) else os.path.getsize(name)
            out = os.path.join(root, f"out-{deg}-{mm}")
            shutil.rmtree(out, ignore_errors=True)
            stdout, wall, rss = measured([args.binary, "bag", name, "--base-frame", "base_link", "--gripper-frame",
                                          "tool0", "--image-topic", "/camera/image_raw", "--target", TARGET,
                                          "--out-dir", out, "--format", "json"])
            rep = json.loads(stdout)
            cycle = STOP_S + MOVE_S
            found = sorted({int((s["stamp_s"] + args.offset - start / 1e9) // cycle) for s in rep["stations"]})
            moving_kept = sum(1 for s in rep["stations"]
                              if (s["stamp_s"] + args.offset - start / 1e9) % cycle > STOP_S)
            frames = rep["frames"] if frames is None else frames
            print(f"## {case}: {args.minutes:g} min {args.storage}, {size / 1e9:.2f} GB, {frames} pictures "
                  f"(written in {written:.0f} s)")
            print(f"handeye bag (one core): {wall:.1f} s, peak RSS {rss:.0f} MB; stops {len(found)} of {n}, "
                  f"{len(rep['stations'])} stations, {moving_kept} while moving; offset "
                  f"{rep['offset_s'] * 1e3:+.2f} ms ± {(rep['offset_sigma_s'] or 0) * 1e3:.2f} "
                  f"(true {args.offset * 1e3:+.2f}, error {(rep['offset_s'] - args.offset) * 1e3:+.2f} ms)")
            fits = [("default", ())]
            if deg or mm:
                fits.append(("given the true robot noise",
                             ("--robot-rot-noise-deg", str(deg), "--robot-trans-noise-mm", str(mm))))
            for label, extra in fits:
                e_mm, e_deg, s_mm, s_deg = solve(args.binary, out, extra)
                fmt = lambda v, d: "[" + ", ".join(f"{x:.{d}f}" for x in v) + "]" if v else "none"  # noqa: E731
                print(f"solve ({label}): X error {e_mm:.3f} mm, {e_deg:.4f}°; 1σ {fmt(s_mm, 3)} mm, {fmt(s_deg, 4)}°")
    finally:
        if not args.keep:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
