#!/usr/bin/env python3
"""The touch test's example cell (README, "Check it with the robot"), written from a simulation's truth:
the camera file (OpenCV FileStorage YAML) and touches.csv, the TCP positions a robot with a pointed
tool would read touching four board corners (the true corners, plus 0.1 mm of touch noise per axis).

The pictures, stations.csv and truth.json came from
  target/release/handeye simulate --stations 10 --seed 21 --target chessboard:9x6:0.025 \\
      --images tests/data/recipes/touch-test --out tests/data/recipes/touch-test/stations.csv \\
      --truth tests/data/recipes/touch-test/truth.json --robot-rot-noise-deg 0.02 --robot-trans-noise-mm 0.05
Then: python3 tests/data/recipes/touch-test/make_touches.py (needs numpy).
"""
import csv
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SQUARE = 0.025
COLS = 9

truth = json.load(open(os.path.join(HERE, "truth.json")))
c = truth["camera"]
with open(os.path.join(HERE, "camera.yml"), "w") as f:
    f.write("%YAML:1.0\n---\n")
    f.write(f"image_width: {c['width']}\nimage_height: {c['height']}\n")
    f.write("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n")
    f.write(f"   data: [ {c['fx']}, 0., {c['cx']}, 0., {c['fy']}, {c['cy']}, 0., 0., 1. ]\n")
    f.write("distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n")
    f.write(f"   data: [ {', '.join(repr(v) for v in c['distortion'])} ]\n")

base_t_target = np.array(truth["target"]["matrix"])
rows = list(csv.DictReader(open(os.path.join(HERE, "stations.csv"))))
rng = np.random.default_rng(7)
touches = [(0, 0), (0, 53), (3, 8), (6, 45)]
with open(os.path.join(HERE, "touches.csv"), "w", newline="") as f:
    out = csv.writer(f)
    out.writerow(list(rows[0].keys()) + ["corner", "touch_x", "touch_y", "touch_z"])
    for station, corner in touches:
        q = np.array([(corner % COLS) * SQUARE, (corner // COLS) * SQUARE, 0.0, 1.0])
        touched = (base_t_target @ q)[:3] + rng.normal(0, 1e-4, 3)
        out.writerow(list(rows[station].values()) + [corner] + [f"{v:.6f}" for v in touched])
