"""Writes the rig as a hand-eye recording: stations.csv and right_intrinsics.yml (see SOURCE.md).

The left camera is the "robot": for each of the 13 views, base_T_gripper = (left_T_board)^-1 by
cv2.solvePnP on OpenCV's own corners (findChessboardCorners + cornerSubPix 11x11) with OpenCV's
calibrateCamera intrinsics of the left camera; the board is the base, the left camera the gripper.
The sensor is the right camera: its picture is the station's `image`. X = left_T_right (eye-in-hand).
right_intrinsics.yml is OpenCV's calibrateCamera of the 13 right pictures, in FileStorage YAML.
left_corners_opencv.csv holds OpenCV's corners of the 13 left pictures (picture, corner, x, y), so
that a test can check the intrinsic calibration against calibrateCamera on the very same corners.

Needs opencv-python-headless and numpy. Run from this folder: python3 make_stations.py
"""
import cv2
import numpy as np

VIEWS = [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14]
OBJ = np.zeros((54, 3), np.float64)
OBJ[:, :2] = np.mgrid[0:9, 0:6].T.reshape(-1, 2) * 0.025
CRIT = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)


def corners(side):
    out = []
    for k in VIEWS:
        g = cv2.imread(f"{side}{k:02d}.jpg", cv2.IMREAD_GRAYSCALE)
        ok, c = cv2.findChessboardCorners(g, (9, 6))
        assert ok, (side, k)
        out.append(cv2.cornerSubPix(g, c, (11, 11), (-1, -1), CRIT))
    return out


def quaternion_wxyz(r):
    q = np.empty(4)
    t = np.trace(r)
    if t > 0:
        s = np.sqrt(t + 1.0) * 2
        q[:] = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    else:
        i = np.argmax(np.diag(r))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k]) * 2
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + k] = (r[k, i] + r[i, k]) / s
    return q if q[0] >= 0 else -q


left = corners("left")
_, kl, dl, _, _ = cv2.calibrateCamera([OBJ.astype(np.float32)] * 13, left, (640, 480), None, None)
right = corners("right")
rms, kr, dr, _, _ = cv2.calibrateCamera([OBJ.astype(np.float32)] * 13, right, (640, 480), None, None)

rows = ["robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,image"]
for k, c in zip(VIEWS, left):
    ok, rvec, tvec = cv2.solvePnP(OBJ, c, kl, dl)
    r, _ = cv2.Rodrigues(rvec)
    # base_T_gripper = board_T_left = (left_T_board)^-1
    rb = r.T
    tb = -r.T @ tvec.ravel()
    q = quaternion_wxyz(rb)
    rows.append(",".join([repr(float(v)) for v in list(tb) + list(q)] + [f"right{k:02d}.jpg"]))
with open("stations.csv", "w") as f:
    f.write("# The OpenCV stereo sample as hand-eye (see SOURCE.md): robot = left camera, sensor = right camera.\n")
    f.write("\n".join(rows) + "\n")

with open("left_corners_opencv.csv", "w") as f:
    f.write("image,corner,x,y\n")
    for k, c in zip(VIEWS, left):
        for i, p in enumerate(c.reshape(-1, 2)):
            f.write(f"left{k:02d}.jpg,{i},{float(p[0])!r},{float(p[1])!r}\n")

fs = cv2.FileStorage("right_intrinsics.yml", cv2.FILE_STORAGE_WRITE)
fs.write("image_width", 640)
fs.write("image_height", 480)
fs.write("camera_matrix", kr)
fs.write("distortion_coefficients", dr)
fs.write("avg_reprojection_error", rms)
fs.release()
