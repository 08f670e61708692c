#!/usr/bin/env python3
"""Large pictures (issue 19): the stereo rig's 13 right pictures (tests/data/opencv-stereo-chessboard,
640 x 480) enlarged 2x, 4x and 6.4x (cv2.resize, bicubic: 1280 x 960, 2560 x 1920, 4096 x 3072), and
the camera file scaled with them. For each size, a Markdown row: how many boards OpenCV's
findChessboardCorners finds and how long it takes, and how many `handeye solve --target` uses, how
long the whole process takes, and how far its X is from stereoCalibrate's (SOURCE.md).

Needs: numpy, opencv-python-headless (pip). Build first: cargo build --release.
Usage: python3 bench/large_pictures.py [--binary target/release/handeye] [--repeat 3]
"""
import argparse
import csv
import json
import os
import subprocess
import tempfile
import time

import cv2
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
RIG = os.path.join(ROOT, "tests", "data", "opencv-stereo-chessboard")
# stereoCalibrate's left_T_right translation, mm (SOURCE.md).
LEFT_T_RIGHT_MM = np.array([83.614, -0.698, -1.029])


def scaled_camera(k):
    fs = cv2.FileStorage(os.path.join(RIG, "right_intrinsics.yml"), cv2.FILE_STORAGE_READ)
    m = fs.getNode("camera_matrix").mat().copy()
    d = fs.getNode("distortion_coefficients").mat()
    w, h = int(fs.getNode("image_width").real()), int(fs.getNode("image_height").real())
    m[0, 0] *= k
    m[1, 1] *= k
    m[0, 2] = (m[0, 2] + 0.5) * k - 0.5
    m[1, 2] = (m[1, 2] + 0.5) * k - 0.5
    return m, d, (round(w * k), round(h * k))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default=os.path.join(ROOT, "target", "release", "handeye"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print("| size | OpenCV findChessboardCorners: boards, s | handeye solve: boards, s (best of runs) | X from stereoCalibrate |")
    print("|---|---|---|---|")
    rows = list(csv.reader(l for l in open(os.path.join(RIG, "stations.csv")) if not l.startswith("#")))
    header, body = rows[0], rows[1:]
    image = header.index("image")
    for k in [1.0, 2.0, 4.0, 6.4]:
        with tempfile.TemporaryDirectory() as tmp:
            m, d, (w, h) = scaled_camera(k)
            out = cv2.FileStorage(os.path.join(tmp, "camera.yml"), cv2.FILE_STORAGE_WRITE)
            out.write("image_width", w)
            out.write("image_height", h)
            out.write("camera_matrix", m)
            out.write("distortion_coefficients", d)
            out.release()
            found, opencv_s = 0, 0.0
            with open(os.path.join(tmp, "stations.csv"), "w", newline="") as f:
                wr = csv.writer(f)
                wr.writerow(header)
                for r in body:
                    grey = cv2.imread(os.path.join(RIG, r[image]), cv2.IMREAD_GRAYSCALE)
                    big = cv2.resize(grey, (w, h), interpolation=cv2.INTER_CUBIC)
                    name = os.path.splitext(r[image])[0] + ".png"
                    cv2.imwrite(os.path.join(tmp, name), big)
                    start = time.perf_counter()
                    ok, _ = cv2.findChessboardCorners(big, (9, 6))
                    opencv_s += time.perf_counter() - start
                    found += bool(ok)
                    wr.writerow(r[:image] + [name] + r[image + 1:])
            best, report = None, None
            for _ in range(args.repeat):
                start = time.perf_counter()
                p = subprocess.run([args.binary, "solve", os.path.join(tmp, "stations.csv"), "--target",
                                    "chessboard:9x6:0.025", "--camera", os.path.join(tmp, "camera.yml"),
                                    "--format", "json"], capture_output=True, text=True)
                took = time.perf_counter() - start
                if p.returncode != 0:
                    report = None
                    err = p.stderr.strip().splitlines()[-1][:160]
                    break
                best = took if best is None else min(best, took)
                report = json.loads(p.stdout)
            if report is None:
                print(f"| {w}×{h} | {found} of 13, {opencv_s:.2f} s | refused: {err} | |")
                continue
            used = sum(1 for i in report["images"] if i["detected"])
            t = np.array([report["transform"]["matrix"][i][3] for i in range(3)]) * 1e3
            off = np.linalg.norm(t - LEFT_T_RIGHT_MM)
            print(f"| {w}×{h} | {found} of 13, {opencv_s:.2f} s | {used} of 13, {best:.2f} s | {off:.2f} mm |")


if __name__ == "__main__":
    main()
