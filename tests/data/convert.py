#!/usr/bin/env python3
"""Writes stations.csv beside each shipped real dataset, in the `handeye solve` input format.

Standard library only. Rotation matrix -> quaternion by Shepperd's method (largest-pivot branch);
17 significant digits, so the CSV carries the source numbers to the last bit. The Rust tests check the
CSV against the source files independently, so this script is not trusted, only convenient.
Run from anywhere: python3 tests/data/convert.py
"""
import json
import math
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
COLUMNS = ("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,"
           "sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz")


def quaternion(m):
    """(w, x, y, z) of the rotation part of a 4x4 row-major matrix, w >= 0."""
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = (0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s)
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = ((m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s)
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = ((m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = ((m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s)
    n = math.sqrt(sum(c * c for c in q))
    sign = -1.0 if q[0] < 0 else 1.0
    return tuple(sign * c / n for c in q)


def row(robot, sensor):
    vals = []
    for m in (robot, sensor):
        vals += [m[0][3], m[1][3], m[2][3]] + list(quaternion(m))
    return ",".join(repr(float(v)) for v in vals)


def write(path, pairs, comment):
    with open(path, "w") as f:
        f.write("# " + comment + "\n")
        f.write(COLUMNS + "\n")
        for robot, sensor in pairs:
            f.write(row(robot, sensor) + "\n")


def moveit():
    d = os.path.join(HERE, "moveit-eye-to-hand")
    samples = json.load(open(os.path.join(d, "pose_samples.json")))
    write(os.path.join(d, "stations.csv"), samples,
          "MoveIt Calibration pose_samples.json (eye-to-hand): robot = eef in base, sensor = object in camera")


def camodocal():
    d = os.path.join(HERE, "camodocal-eye-to-hand")
    text = open(os.path.join(d, "TransformPairsInput.yml")).read()
    mats = {}
    for name, data in re.findall(r"(T[12]_\d+): !!opencv-matrix.*?data: \[([^\]]*)\]", text, re.S):
        v = [float(x) for x in data.replace("\n", " ").split(",")]
        mats[name] = [v[0:4], v[4:8], v[8:12], v[12:16]]
    n = int(re.search(r"frameCount: (\d+)", text).group(1))
    pairs = [(mats["T1_%d" % i], mats["T2_%d" % i]) for i in range(n)]
    write(os.path.join(d, "stations.csv"), pairs,
          "handeye_calib_camodocal TransformPairsInput.yml (eye-to-hand): robot = T1 (ee in base), sensor = T2 (tag in camera)")


if __name__ == "__main__":
    moveit()
    camodocal()
