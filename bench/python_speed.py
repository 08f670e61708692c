#!/usr/bin/env python3
"""The Python package's cost over the Rust library, and its speed against cv2.calibrateHandEye.

1. Per-call overhead at 20 stations: the same simulated run as the Criterion bench of the library
   (`cargo bench -p handeye --bench solve`: 20 stations, eye-in-hand, 0.1° / 1 mm, seed 42; the
   same `simulate`, so the same stations) solved from Python, against the library's `calibrate` on
   it timed inside Rust in the same process (`handeye._time_calibrate`). Each call is timed alone,
   1,000 calls in turn seven times, and each figure is the lower quartile of its 7,000 times: this
   machine's two cores are shared, noise only ever adds time, and medians taken minutes apart
   differ by more than the overhead.
   For `handeye.solve` (arrays in, a Result out; the report is built only when asked for) and the
   drop-in `handeye.calibrate_hand_eye` (OpenCV's lists of 3×3 and 3×1 in, two arrays out), with `ml`
   and with `tsai`. Criterion's own median is shown beside them.
2. 1,000 stations (the same simulation at that size): `handeye.calibrate_hand_eye` (default `ml`)
   against `cv2.calibrateHandEye(..., CALIB_HAND_EYE_TSAI)`, in the same process.

Run it with a Python that has the package, numpy and opencv-python-headless, e.g. the venv
.ci/run makes: target/ci-venv/bin/python bench/python_speed.py
Writes a Markdown table to stdout.
"""
import json
import os
import statistics
import subprocess
import sys
import time

import cv2
import numpy as np

import handeye

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CRITERION = os.path.join(ROOT, "target", "criterion")


def criterion_median_us(*parts):
    with open(os.path.join(CRITERION, *parts, "new", "estimates.json")) as f:
        return json.load(f)["median"]["point_estimate"] / 1e3


def times_us(call, repeat):
    call()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append((time.perf_counter() - start) * 1e6)
    return times


def median_us(call, repeat):
    return statistics.median(times_us(call, repeat))


def lower_quartile(times):
    return float(np.percentile(times, 25))


def opencv_lists(robot, sensor):
    return ([p[:3, :3] for p in robot], [p[:3, 3].reshape(3, 1) for p in robot],
            [p[:3, :3] for p in sensor], [p[:3, 3].reshape(3, 1) for p in sensor])


def main():
    subprocess.run(["cargo", "bench", "-q", "-p", "handeye", "--bench", "solve", "--",
                    "default/ml/20$|default/ml/1000$|method/tsai/20$"],
                   cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    criterion = {"ml": criterion_median_us("default", "ml", "20"), "tsai": criterion_median_us("method", "tsai", "20")}
    robot, sensor, _ = handeye.simulate(20, seed=42, rot_noise_deg=0.1, trans_noise_mm=1.0)
    lists = opencv_lists(robot, sensor)
    stacked = (robot[:, :3, :3], robot[:, :3, 3], sensor[:, :3, :3], sensor[:, :3, 3])
    print("### Per-call overhead over the Rust library, 20 stations\n")
    print("| call | method | Python µs | Rust `calibrate`, same process, µs | overhead µs | Criterion median µs |")
    print("|---|---|---|---|---|---|")
    for method in ("ml", "tsai"):
        for label, call in (
            ("`handeye.solve(robot, sensor)`", lambda: handeye.solve(robot, sensor, method=method)),
            ("`handeye.calibrate_hand_eye(R, t, R, t)`, lists as OpenCV takes them",
             lambda: handeye.calibrate_hand_eye(*lists, method=method)),
            ("`handeye.calibrate_hand_eye(R, t, R, t)`, (N, 3, 3) and (N, 3) arrays",
             lambda: handeye.calibrate_hand_eye(*stacked, method=method)),
        ):
            py_times, rust_times = [], []
            for _ in range(7):
                py_times += times_us(call, 1000)
                rust_times += handeye._time_calibrate(robot, sensor, method, 1000)
            py, rust = lower_quartile(py_times), lower_quartile(rust_times)
            print(f"| {label} | {method} | {py:.1f} | {rust:.1f} | {py - rust:.1f} | {criterion[method]:.1f} |")
    print()
    robot, sensor, _ = handeye.simulate(1000, seed=42, rot_noise_deg=0.1, trans_noise_mm=1.0)
    lists = opencv_lists(robot, sensor)
    ours = median_us(lambda: handeye.calibrate_hand_eye(*lists), 20)
    ours_tsai = median_us(lambda: handeye.calibrate_hand_eye(*lists, method="tsai"), 3)
    start = time.perf_counter()
    cv2.calibrateHandEye(*lists, method=cv2.CALIB_HAND_EYE_TSAI)
    cv_tsai = (time.perf_counter() - start) * 1e6
    print("### 1,000 stations, the same process\n")
    print("| call | median ms | vs cv2 TSAI |")
    print("|---|---|---|")
    print(f"| `cv2.calibrateHandEye(..., CALIB_HAND_EYE_TSAI)` (one run) | {cv_tsai / 1e3:.0f} | 1× |")
    print(f"| `handeye.calibrate_hand_eye(...)` (default `ml`) | {ours / 1e3:.1f} | {cv_tsai / ours:.0f}× faster |")
    print(f"| `handeye.calibrate_hand_eye(..., method='tsai')` (all 499,500 pairs) | {ours_tsai / 1e3:.0f} | "
          f"{cv_tsai / ours_tsai:.0f}× faster |")
    print(f"\nRust `calibrate` (ml) at 1,000 stations, Criterion median: {criterion_median_us('default', 'ml', '1000') / 1e3:.1f} ms")


if __name__ == "__main__":
    sys.exit(main())
