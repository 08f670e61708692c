#!/usr/bin/env python3
"""From pictures: `handeye` against OpenCV's pipeline and an independent scipy reference.

Three parts, each a Markdown table on stdout:

1. Intrinsics of the 13 left pictures of tests/data/opencv-stereo-chessboard: `handeye camera`
   against cv2.calibrateCamera on OpenCV's corners (findChessboardCorners + cornerSubPix with the
   11 x 11 window of SOURCE.md, and with smaller windows).
2. The stereo rig as hand-eye (SOURCE.md: robot = left camera, sensor = right camera, X =
   left_T_right): X against stereoCalibrate's, and the leave-one-picture-out reprojection error
   (fit on 12 pictures, predict the 13th picture's corners from its robot pose), for
   - `handeye solve --target` (the pixel-level fit);
   - OpenCV's pose-level pipeline: solvePnP on OpenCV's corners, then calibrateHandEye, each method;
   - the scipy reference: least squares on the pixels, written here from the definition (unknowns
     X and the constant transform, residuals the corners' reprojection errors, no robust loss),
     on OpenCV's corners and on handeye's (`handeye detect --corners`).
   The held-out corners are either set; both are shown.
3. Renders: `handeye simulate --images`, 20 stations, both setups, several seeds, the image noise
   chosen so that the detected corners are about 0.2 px from the truth. RMS error of X against the
   truth for handeye, the scipy reference (on handeye's corners and on OpenCV's) and OpenCV's
   pipeline (its corners, solvePnP with the true camera, calibrateHandEye: every method, and the
   best).

OpenCV's corner order is settled the way handeye's is (the square between corners 0, 1, 9 and 10
is black), so that no pipeline loses a picture to a flipped board.

Needs: numpy, scipy, opencv-python-headless (pip). Build first: cargo build --release.
Usage: python3 bench/compare_images.py [--seeds 10] [--image-noise 8] [--binary target/release/handeye]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

sys.path.insert(0, os.path.dirname(__file__))
from compare_opencv import HAND_EYE, error, homogeneous  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RIG = os.path.join(ROOT, "tests", "data", "opencv-stereo-chessboard")
TARGET = "chessboard:9x6:0.025"
COLS, ROWS, SQUARE = 9, 6, 0.025
OBJ = np.zeros((COLS * ROWS, 3), np.float64)
OBJ[:, :2] = np.mgrid[0:COLS, 0:ROWS].T.reshape(-1, 2) * SQUARE
CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)


# ---------- geometry

def inv(m):
    return np.linalg.inv(m)


def pose(rvec, tvec):
    return homogeneous(cv2.Rodrigues(np.asarray(rvec, np.float64))[0], np.asarray(tvec, np.float64).ravel())


def nearest_rotation(m):
    u, _, vt = np.linalg.svd(m)
    return u @ np.diag([1, 1, np.linalg.det(u @ vt)]) @ vt


def quat_matrix(w, x, y, z):
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def motion(setup, base_t_gripper):
    """A_i of the model sensor_T_target_i = X^-1 A_i Z."""
    return inv(base_t_gripper) if setup == "eye-in-hand" else base_t_gripper


def constant(setup, robots, x, sensors):
    """Z averaged over the stations: Z = A_i^-1 X sensor_T_target_i."""
    zs = [inv(motion(setup, r)) @ x @ s for r, s in zip(robots, sensors)]
    z = np.mean(zs, axis=0)
    z[:3, :3] = nearest_rotation(z[:3, :3])
    z[3] = [0, 0, 0, 1]
    return z


def project(sensor_t_target, camera):
    k, d = camera
    r, _ = cv2.Rodrigues(sensor_t_target[:3, :3])
    p, _ = cv2.projectPoints(OBJ, r, sensor_t_target[:3, 3], k, d)
    return p.reshape(-1, 2)


def predict(setup, base_t_gripper, x, z, camera):
    return project(inv(x) @ motion(setup, base_t_gripper) @ z, camera)


def rms(a, b):
    return math.sqrt(np.mean(np.sum((np.asarray(a) - np.asarray(b)) ** 2, axis=1)))


# ---------- OpenCV's side

def opencv_corners(path, window=11):
    grey = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    ok, c = cv2.findChessboardCorners(grey, (COLS, ROWS))
    if not ok:
        return None
    c = cv2.cornerSubPix(grey, c, (window, window), (-1, -1), CRITERIA).reshape(-1, 2).astype(np.float64)
    # Corner 0 at the black square: the mean grey inside the first square against its neighbour.
    def cell(k):
        quad = c[[k, k + 1, k + COLS, k + COLS + 1]]
        centre = quad.mean(axis=0)
        return float(cv2.getRectSubPix(grey, (3, 3), tuple(centre)).mean())
    return c if cell(0) < cell(1) else c[::-1].copy()


def opencv_pnp(corners, camera):
    ok, rvec, tvec = cv2.solvePnP(OBJ, corners, camera[0], camera[1])
    return pose(rvec, tvec)


def opencv_hand_eye(setup, robots, sensors):
    """X from each of calibrateHandEye's methods (eye-to-hand: gripper_T_base as the robot pose)."""
    t6 = [r if setup == "eye-in-hand" else inv(r) for r in robots]
    out = {}
    for name, flag in HAND_EYE.items():
        try:
            r, t = cv2.calibrateHandEye([m[:3, :3] for m in t6], [m[:3, 3].reshape(3, 1) for m in t6],
                                        [m[:3, :3] for m in sensors], [m[:3, 3].reshape(3, 1) for m in sensors],
                                        method=flag)
            x = homogeneous(r, t)
            out[name] = x if np.all(np.isfinite(x)) else None
        except cv2.error:
            out[name] = None
    return out


def read_opencv_camera(path):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    camera = (fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat().ravel())
    fs.release()
    return camera


def write_opencv_camera(path, camera, size):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", size[0])
    fs.write("image_height", size[1])
    fs.write("camera_matrix", camera[0])
    fs.write("distortion_coefficients", np.asarray(camera[1], np.float64).reshape(-1, 1))
    fs.release()


# ---------- the scipy reference

def reference(setup, robots, corners, camera, x0):
    """Reprojection least squares over X and Z, from the definition; started at x0."""
    sensors0 = [opencv_pnp(c, camera) for c in corners]
    z0 = constant(setup, robots, x0, sensors0)
    a = [motion(setup, r) for r in robots]
    k, d = camera

    def unpack(p):
        return pose(p[0:3], p[3:6]), pose(p[6:9], p[9:12])

    def residuals(p):
        x, z = unpack(p)
        w = inv(x)
        out = []
        for ai, c in zip(a, corners):
            s = w @ ai @ z
            r, _ = cv2.Rodrigues(s[:3, :3])
            proj, _ = cv2.projectPoints(OBJ, r, s[:3, 3], k, d)
            out.append((proj.reshape(-1, 2) - c).ravel())
        return np.concatenate(out)

    p0 = np.concatenate([cv2.Rodrigues(x0[:3, :3])[0].ravel(), x0[:3, 3],
                         cv2.Rodrigues(z0[:3, :3])[0].ravel(), z0[:3, 3]])
    fit = least_squares(residuals, p0, method="lm", xtol=1e-12, ftol=1e-12)
    return unpack(fit.x)


# ---------- handeye's side

def read_robot_rows(path):
    """The robot poses and picture names of a stations CSV with an `image` column."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    robots = []
    for r in rows:
        robots.append(homogeneous(quat_matrix(*(float(r[f"robot_q{a}"]) for a in "wxyz")),
                                  np.array([float(r[f"robot_t{a}"]) for a in "xyz"])))
    return robots, [r["image"] for r in rows]


def write_stations(path, robots, images):
    with open(path, "w") as f:
        f.write("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,image\n")
        for r, image in zip(robots, images):
            q = Rotation.from_matrix(r[:3, :3]).as_quat()
            f.write(",".join(repr(float(v)) for v in list(r[:3, 3]) + [q[3], q[0], q[1], q[2]]) + f",{image}\n")


def matrix(report):
    return np.array(report["matrix"], np.float64)


def handeye_solve(binary, stations, setup, camera_file, extra=()):
    out = subprocess.run([binary, "solve", stations, "--setup", setup, "--target", TARGET,
                          "--camera", camera_file, "--format", "json", "--allow-undetermined", *extra],
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    report = json.loads(out.stdout)
    return matrix(report["transform"]), matrix(report["target"])


def handeye_corners(binary, stations, setup, camera_file, folder):
    poses, corners = os.path.join(folder, "poses.csv"), os.path.join(folder, "corners.json")
    subprocess.run([binary, "detect", stations, "--target", TARGET, "--camera", camera_file,
                    "--out", poses, "--corners", corners, "--force"], check=True, capture_output=True)
    with open(corners) as f:
        return {c["station"] - 1: np.array(c["pixels"], np.float64) for c in json.load(f)}


# ---------- 1. intrinsics

def handeye_camera(binary, pictures, extra=(), target=TARGET):
    """`handeye camera` on the pictures: (camera matrix, distortion, RMS px)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "camera.yml")
        subprocess.run([binary, "camera", *pictures, "--target", target, "--out", out, *extra], check=True,
                       capture_output=True)
        fs = cv2.FileStorage(out, cv2.FILE_STORAGE_READ)
        k, d = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat().ravel()
        rms_ours = fs.getNode("avg_reprojection_error").real()
        fs.release()
    return k, d, rms_ours


def opencv_camera(pictures, window, size):
    """cv2.calibrateCamera on OpenCV's corners (cornerSubPix window × window) of the pictures that show
    the whole board: (camera matrix, distortion, RMS px, pictures used)."""
    corners = [c for c in (opencv_corners(p, window) for p in pictures) if c is not None]
    r, kc, dc, _, _ = cv2.calibrateCamera([OBJ.astype(np.float32)] * len(corners),
                                          [c.astype(np.float32) for c in corners], size, None, None)
    return kc, dc.ravel(), r, len(corners)


def intrinsics(binary):
    left = [os.path.join(RIG, f"left{k:02d}.jpg") for k in (1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14)]
    rows = [("handeye camera", *handeye_camera(binary, left)[::2])]
    for window in (11, 7, 5):
        kc, _, r, _ = opencv_camera(left, window, (640, 480))
        rows.append((f"OpenCV, cornerSubPix {window}×{window}", kc, r))
    k11, _, r11 = handeye_camera(binary, left, ("--subpix-window", "11"))
    rows.insert(1, ("handeye camera --subpix-window 11", k11, r11))
    ref = rows[2][1]
    print("### Intrinsics: the 13 left pictures\n")
    print("| corners and solver | fx | fy | cx | cy | RMS px | fx, fy vs OpenCV 11×11 | cx, cy vs OpenCV 11×11 |")
    print("|---|---|---|---|---|---|---|---|")
    for name, kk, r in rows:
        dfx, dfy = 100 * (kk[0, 0] / ref[0, 0] - 1), 100 * (kk[1, 1] / ref[1, 1] - 1)
        dcx, dcy = kk[0, 2] - ref[0, 2], kk[1, 2] - ref[1, 2]
        print(f"| {name} | {kk[0, 0]:.2f} | {kk[1, 1]:.2f} | {kk[0, 2]:.2f} | {kk[1, 2]:.2f} | {r:.3f} "
              f"| {dfx:+.2f} %, {dfy:+.2f} % | {dcx:+.2f}, {dcy:+.2f} px |")
    print()


# ---------- 2. the rig

def rig(binary):
    stations = os.path.join(RIG, "stations.csv")
    camera_file = os.path.join(RIG, "right_intrinsics.yml")
    right = read_opencv_camera(camera_file)
    robots, images = read_robot_rows(stations)
    paths = [os.path.join(RIG, i) for i in images]
    cv_right = [opencv_corners(p) for p in paths]
    cv_left = [opencv_corners(p.replace("right", "left")) for p in paths]
    # stereoCalibrate's answer, intrinsics fixed at calibrateCamera's (as SOURCE.md).
    left_camera = cv2.calibrateCamera([OBJ.astype(np.float32)] * len(cv_left),
                                      [c.astype(np.float32) for c in cv_left], (640, 480), None, None)[1:3]
    _, _, _, _, _, r, t, _, _ = cv2.stereoCalibrate(
        [OBJ.astype(np.float32)] * len(cv_left), [c.astype(np.float32) for c in cv_left],
        [c.astype(np.float32) for c in cv_right], left_camera[0], left_camera[1], right[0], right[1],
        (640, 480), flags=cv2.CALIB_FIX_INTRINSIC)
    truth = inv(homogeneous(r, t))  # left_T_right

    with tempfile.TemporaryDirectory() as tmp:
        ours_corners = handeye_corners(binary, stations, "eye-in-hand", camera_file, tmp)
        ours_corners = [ours_corners[i] for i in range(len(paths))]

        def ours(keep):
            path = os.path.join(tmp, "keep.csv")
            write_stations(path, [robots[i] for i in keep], [paths[i] for i in keep])
            return handeye_solve(binary, path, "eye-in-hand", camera_file)

        def opencv(keep):
            sensors = [opencv_pnp(cv_right[i], right) for i in keep]
            rs = [robots[i] for i in keep]
            return {m: (x, constant("eye-in-hand", rs, x, sensors)) if x is not None else None
                    for m, x in opencv_hand_eye("eye-in-hand", rs, sensors).items()}

        def scipy_on(corners):
            def fit(keep):
                x0 = opencv(keep)["park"][0]
                return reference("eye-in-hand", [robots[i] for i in keep], [corners[i] for i in keep], right, x0)
            return fit

        def ours_subpix(keep):
            path = os.path.join(tmp, "keep.csv")
            write_stations(path, [robots[i] for i in keep], [paths[i] for i in keep])
            return handeye_solve(binary, path, "eye-in-hand", camera_file, ("--subpix-window", "11"))

        pipelines = [("handeye solve --target", ours), ("handeye solve --target --subpix-window 11", ours_subpix),
                     ("scipy reference, OpenCV's corners", scipy_on(cv_right)),
                     ("scipy reference, handeye's corners", scipy_on(ours_corners))]
        everyone = list(range(len(paths)))
        answers = {name: f(everyone) for name, f in pipelines}
        for m, xz in opencv(everyone).items():
            answers[f"OpenCV solvePnP + calibrateHandEye {m}"] = xz
        held = {name: [] for name in answers}
        for k in everyone:
            keep = [i for i in everyone if i != k]
            fits = {name: f(keep) for name, f in pipelines}
            fits.update({f"OpenCV solvePnP + calibrateHandEye {m}": xz for m, xz in opencv(keep).items()})
            for name, xz in fits.items():
                if xz is None:
                    held[name].append(None)
                    continue
                p = predict("eye-in-hand", robots[k], xz[0], xz[1], right)
                held[name].append((np.sum((p - cv_right[k]) ** 2, axis=1), np.sum((p - ours_corners[k]) ** 2, axis=1)))

    print("### The stereo rig as hand-eye (X = left_T_right)\n")
    print("| pipeline | rotation from stereoCalibrate ° | translation mm | left-out RMS px, OpenCV's corners "
          "| left-out RMS px, handeye's corners |")
    print("|---|---|---|---|---|")
    for name, xz in answers.items():
        if xz is None or any(h is None for h in held[name]):
            print(f"| {name} | failed | | | |")
            continue
        e = error(xz[0], truth)
        a = math.sqrt(np.mean(np.concatenate([h[0] for h in held[name]])))
        b = math.sqrt(np.mean(np.concatenate([h[1] for h in held[name]])))
        print(f"| {name} | {e[0]:.4f} | {e[1]:.3f} | {a:.3f} | {b:.3f} |")
    print()


# ---------- 3. renders

def renders(binary, seeds, image_noise, window):
    methods = ["handeye solve --target", "scipy reference, handeye's corners", "scipy reference, OpenCV's corners"]
    methods += [f"OpenCV {m}" for m in HAND_EYE]
    print(f"### Renders: 20 stations, {seeds} seeds a setup, blur 0.7 px, image noise {image_noise} grey levels, "
          f"OpenCV's cornerSubPix {window}×{window}\n")
    print("| setup | pipeline | RMS rotation error ° | RMS translation error mm | ratio to the scipy reference "
          "(handeye's corners) |")
    print("|---|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        errors = {m: [] for m in methods}
        corner_errors = {"handeye": [], "OpenCV": []}
        for seed in range(1, seeds + 1):
            with tempfile.TemporaryDirectory() as tmp:
                stations, truth_file = os.path.join(tmp, "stations.csv"), os.path.join(tmp, "truth.json")
                subprocess.run([binary, "simulate", "--stations", "20", "--setup", setup, "--seed", str(seed),
                                "--images", os.path.join(tmp, "pictures"), "--image-noise", str(image_noise),
                                "--out", stations, "--truth", truth_file], check=True, capture_output=True)
                with open(truth_file) as f:
                    truth = json.load(f)
                cam = truth["camera"]
                camera = (np.array([[cam["fx"], 0, cam["cx"]], [0, cam["fy"], cam["cy"]], [0, 0, 1]], np.float64),
                          np.array(cam["distortion"], np.float64))
                camera_file = os.path.join(tmp, "camera.yml")
                write_opencv_camera(camera_file, camera, (cam["width"], cam["height"]))
                x_true, z_true = matrix(truth["transform"]), matrix(truth["target"])
                robots, images = read_robot_rows(stations)
                paths = [os.path.join(tmp, i) for i in images]
                true_corners = [predict(setup, r, x_true, z_true, camera) for r in robots]

                x, _ = handeye_solve(binary, stations, setup, camera_file)
                errors["handeye solve --target"].append(error(x, x_true))
                ours = handeye_corners(binary, stations, setup, camera_file, tmp)
                cv = {i: c for i, c in enumerate(opencv_corners(p, window) for p in paths) if c is not None}
                for i, c in ours.items():
                    corner_errors["handeye"].append(rms(c, true_corners[i]) ** 2)
                for i, c in cv.items():
                    corner_errors["OpenCV"].append(rms(c, true_corners[i]) ** 2)
                seen = sorted(cv)
                sensors = [opencv_pnp(cv[i], camera) for i in seen]
                xs = opencv_hand_eye(setup, [robots[i] for i in seen], sensors)
                for m, xm in xs.items():
                    errors[f"OpenCV {m}"].append(error(xm, x_true) if xm is not None else (math.inf, math.inf))
                for name, corners in (("handeye's", ours), ("OpenCV's", cv)):
                    idx = sorted(corners)
                    x0 = opencv_hand_eye(setup, [robots[i] for i in idx],
                                         [opencv_pnp(corners[i], camera) for i in idx])["park"]
                    xr, _ = reference(setup, [robots[i] for i in idx], [corners[i] for i in idx], camera, x0)
                    errors[f"scipy reference, {name} corners"].append(error(xr, x_true))
        base = None
        table = {}
        for m in methods:
            e = np.array(errors[m])
            table[m] = (math.sqrt(np.mean(e[:, 0] ** 2)), math.sqrt(np.mean(e[:, 1] ** 2)))
        base = table["scipy reference, handeye's corners"]
        best = min((m for m in methods if m.startswith("OpenCV")), key=lambda m: table[m][1])
        for m in methods:
            r, t = table[m]
            label = m + (" (best OpenCV)" if m == best else "")
            print(f"| {setup} | {label} | {r:.4f} | {t:.4f} | {r / base[0]:.2f} / {t / base[1]:.2f} |")
        c = {k: math.sqrt(np.mean(v)) for k, v in corner_errors.items()}
        print(f"| {setup} | corners from the truth: handeye {c['handeye']:.3f} px, OpenCV {c['OpenCV']:.3f} px "
              f"({len(corner_errors['handeye'])} and {len(corner_errors['OpenCV'])} of {20 * seeds} pictures) | | | |")
    print()


# ---------- 4. intrinsics on renders

def render_intrinsics(binary, seeds, image_noise, square):
    """Which corners give the true camera: pictures rendered with the rig's left camera (OpenCV's
    calibrateCamera of SOURCE.md), `handeye camera` with either refiner and cv2.calibrateCamera on
    cornerSubPix corners, each against the camera the pictures were drawn with. A 50 mm square puts
    the board's squares at a median of about 38 px, as on the rig's pictures (40 px); 25 mm at 19 px."""
    target = f"chessboard:{COLS}x{ROWS}:{square}"
    fields = ("fx", "fy", "cx", "cy")
    rows = {"handeye camera": [], "handeye camera --subpix-window 11": [],
            "OpenCV, cornerSubPix 11×11": [], "OpenCV, cornerSubPix 5×5": []}
    rms_of = {name: [] for name in rows}
    with tempfile.TemporaryDirectory() as tmp:
        camera_file = os.path.join(tmp, "rig-left.yml")
        k_rig = np.array([[536.073, 0, 342.370], [0, 536.016, 235.537], [0, 0, 1]])
        d_rig = np.array([-0.26509, -0.04674, 0.00183, -0.00031, 0.25232])
        write_opencv_camera(camera_file, (k_rig, d_rig), (640, 480))
        for seed in range(1, seeds + 1):
            folder = os.path.join(tmp, f"seed{seed}")
            stations = os.path.join(folder, "stations.csv")
            os.makedirs(folder)
            subprocess.run([binary, "simulate", "--stations", "13", "--setup", "eye-in-hand", "--seed", str(seed),
                            "--images", os.path.join(folder, "pictures"), "--camera", camera_file, "--target", target,
                            "--image-noise", str(image_noise), "--out", stations], check=True, capture_output=True)
            _, images = read_robot_rows(stations)
            pictures = [os.path.join(folder, i) for i in images]
            for name, extra in (("handeye camera", ()), ("handeye camera --subpix-window 11", ("--subpix-window", "11"))):
                k, _, r = handeye_camera(binary, pictures, extra, target)
                rows[name].append(k)
                rms_of[name].append(r)
            for window in (11, 5):
                k, _, r, _ = opencv_camera(pictures, window, (640, 480))
                rows[f"OpenCV, cornerSubPix {window}×{window}"].append(k)
                rms_of[f"OpenCV, cornerSubPix {window}×{window}"].append(r)
    true = {"fx": k_rig[0, 0], "fy": k_rig[1, 1], "cx": k_rig[0, 2], "cy": k_rig[1, 2]}
    print(f"### Intrinsics on renders: 13 pictures of {target} drawn with the rig's left camera, {seeds} seeds, "
          f"blur 0.7 px, image noise {image_noise} grey levels\n")
    print("| corners and solver | RMS fx error % | RMS fy error % | RMS cx error px | RMS cy error px | fit RMS px |")
    print("|---|---|---|---|---|---|")
    at = {"fx": (0, 0), "fy": (1, 1), "cx": (0, 2), "cy": (1, 2)}
    for name, ks in rows.items():
        errs = []
        for f in fields:
            e = np.array([k[at[f]] - true[f] for k in ks])
            if f in ("fx", "fy"):
                e = 100 * e / true[f]
            errs.append(math.sqrt(np.mean(e ** 2)))
        print(f"| {name} | {errs[0]:.3f} | {errs[1]:.3f} | {errs[2]:.2f} | {errs[3]:.2f} "
              f"| {np.mean(rms_of[name]):.3f} |")
    print()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--image-noise", type=float, default=8.0)
    parser.add_argument("--window", type=int, default=11, help="OpenCV's cornerSubPix window on the renders")
    parser.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "handeye"))
    parser.add_argument("--squares", type=float, nargs="+", default=[0.05, 0.025],
                        help="board squares (m) of the rendered intrinsics")
    parser.add_argument("--only", choices=["intrinsics", "rig", "renders", "render-intrinsics"])
    args = parser.parse_args()
    if args.only in (None, "intrinsics"):
        intrinsics(args.binary)
    if args.only in (None, "rig"):
        rig(args.binary)
    if args.only in (None, "renders"):
        renders(args.binary, args.seeds, args.image_noise, args.window)
    if args.only in (None, "render-intrinsics"):
        for square in args.squares:
            render_intrinsics(args.binary, args.seeds, args.image_noise, square)


if __name__ == "__main__":
    main()
