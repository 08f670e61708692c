#!/usr/bin/env python3
"""Detection under perspective: `handeye`'s detector against OpenCV's on the same renders.

`cargo run --release -p handeye-vision --example keystone` renders 16 pictures of the 9 × 6 board at
each tilt (640 × 480, blur 0.7 px, noise 2 grey levels) and reports what our detector found; this
script runs cv2.findChessboardCorners + cornerSubPix (5 × 5 and 11 × 11 windows) on the same files
and prints, per tilt, how many boards each found and the RMS distance of the found corners from the
truth. Writes a Markdown table to stdout.

Needs: numpy, opencv-python-headless (pip).
Usage: python3 bench/keystone.py
"""
import collections
import csv
import io
import math
import os
import subprocess
import tempfile

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def opencv(path, window):
    grey = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    ok, corners = cv2.findChessboardCorners(grey, (9, 6))
    if not ok:
        return None
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    return cv2.cornerSubPix(grey, corners, (window, window), (-1, -1), criteria).reshape(-1, 2)


def rms(found, truth):
    # OpenCV may number a symmetric-looking board from the other end; compare in both orders.
    return min(math.sqrt(np.mean(np.sum((f - truth) ** 2, axis=1))) for f in (found, found[::-1]))


def main():
    out = tempfile.mkdtemp(prefix="handeye-keystone-")
    run = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "handeye-vision", "--example", "keystone", "--", out],
        cwd=ROOT, check=True, capture_output=True, text=True)
    ours = list(csv.DictReader(io.StringIO(run.stdout)))
    truth = collections.defaultdict(list)
    with open(os.path.join(out, "truth.csv")) as f:
        for row in csv.DictReader(f):
            truth[row["file"]].append((float(row["x"]), float(row["y"])))
    rows = collections.OrderedDict()
    for r in ours:
        t = rows.setdefault(r["tilt_deg"], {"n": 0, "keystone": [], "ours": [], "cv5": [], "cv11": []})
        t["n"] += 1
        t["keystone"].append(float(r["keystone"]))
        if r["found"] == "1":
            t["ours"].append(float(r["rms_px"]))
        true = np.array(truth[r["file"]])
        for key, window in (("cv5", 5), ("cv11", 11)):
            found = opencv(os.path.join(out, r["file"]), window)
            if found is not None:
                t[key].append(rms(found, true))
    print("| tilt | keystone | handeye found | handeye RMS px | OpenCV found | OpenCV RMS px (5×5) | OpenCV RMS px (11×11) |")
    print("|---|---|---|---|---|---|---|")
    fmt = lambda v: f"{math.sqrt(np.mean(np.square(v))):.3f}" if v else "–"
    for tilt, t in rows.items():
        print(f"| {tilt}° | {100 * np.mean(t['keystone']):.0f} % | {len(t['ours'])}/{t['n']} | {fmt(t['ours'])} "
              f"| {len(t['cv5'])}/{t['n']} | {fmt(t['cv5'])} | {fmt(t['cv11'])} |")


if __name__ == "__main__":
    main()
