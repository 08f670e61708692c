"""Writes robot.csv and sensor.csv: a controller's log at 125 Hz and a tracker's at 30 Hz, each in its
own clock (the tracker's 42 ms ahead of the controller's: robot time = sensor time - 0.042 s), of an
eye-in-hand robot that stops six times. The tracker's poses carry 0.1 mm and 0.02° of noise (seeded).
`python tests/data/streams/make_streams.py` (numpy, scipy) rewrites them."""
import os

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

HERE = os.path.dirname(os.path.abspath(__file__))
OFFSET_S = -0.042
STOP_S, MOVE_S = 0.6, 0.8


def pose(rotvec, t):
    m = np.eye(4)
    m[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    m[:3, 3] = t
    return m


X = pose([0.05, -0.1, 1.2], [0.03, -0.06, 0.08])  # gripper_T_sensor, the truth
BASE_T_TARGET = pose([0.0, 0.0, 0.3], [0.6, 0.1, 0.0])
TILTS = [(0.0, 0.0, 0.0), (0.35, 0.0, 0.4), (-0.3, 0.2, -0.5), (0.1, -0.35, 1.0), (0.25, 0.3, -1.2), (-0.2, -0.25, 0.7)]


def stops():
    out = []
    for (a, b, c), d in zip(TILTS, [0.45, 0.40, 0.50, 0.42, 0.48, 0.44]):
        r = (Rotation.from_rotvec([a, b, 0]) * Rotation.from_rotvec([0, 0, c])).as_matrix()
        s = np.eye(4)
        s[:3, :3] = r
        s[:3, 3] = -(r @ [0.105, 0.06, 0]) + [0.01, -0.01, d]
        out.append(BASE_T_TARGET @ np.linalg.inv(s) @ np.linalg.inv(X))
    return out


def robot_at(poses, t):
    cycle = STOP_S + MOVE_S
    i = min(int(t // cycle), len(poses) - 1)
    u = t - i * cycle
    if u <= STOP_S or i == len(poses) - 1:
        return poses[i]
    s = (u - STOP_S) / MOVE_S
    s = s * s * (3 - 2 * s)
    a, b = poses[i], poses[i + 1]
    m = np.eye(4)
    m[:3, :3] = Slerp([0, 1], Rotation.from_matrix([a[:3, :3], b[:3, :3]]))(s).as_matrix()
    m[:3, 3] = (1 - s) * a[:3, 3] + s * b[:3, 3]
    return m


def row(t, m):
    x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
    return ",".join(f"{v:.9f}" for v in (t, *m[:3, 3], w, x, y, z))


def main():
    rng = np.random.default_rng(4)
    poses = stops()
    duration = (STOP_S + MOVE_S) * (len(poses) - 1) + STOP_S
    with open(os.path.join(HERE, "robot.csv"), "w") as f:
        f.write("time,robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n")
        for k in range(int(duration * 125) + 1):
            # The controller's clock starts at 1000 s.
            f.write(row(1000 + k / 125, robot_at(poses, k / 125)) + "\n")
    with open(os.path.join(HERE, "sensor.csv"), "w") as f:
        f.write("time,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz\n")
        k = 0
        while True:
            stamp = 1000 - OFFSET_S + k / 30  # the tracker's clock
            t = stamp + OFFSET_S - 1000
            k += 1
            if t > duration:
                break
            seen = np.linalg.inv(X) @ np.linalg.inv(robot_at(poses, t)) @ BASE_T_TARGET
            noise = pose(rng.normal(0, np.radians(0.02), 3), rng.normal(0, 0.1e-3, 3))
            f.write(row(stamp, noise @ seen) + "\n")


if __name__ == "__main__":
    main()
