"""Pictures of a ChArUco board drawn by OpenCV itself, with their true corners (see SOURCE.md).

OpenCV's CharucoBoard((7, 5), 0.04, 0.03, DICT_4X4_50) (7 × 5 squares of 40 mm, markers of 30 mm,
OpenCV's layout since 4.6) is drawn by generateImage at 200 px per square on a white margin, then
seen by a 640 × 480 pinhole camera (fx = fy = 600, cx = 320, cy = 240, no distortion) from four
poses: the board image is warped at 4× the picture's resolution and averaged down (anti-aliasing),
blurred by σ = 0.6 px. The truth is cv2.projectPoints of board.getChessboardCorners() at each pose.

Writes picture1.png … picture4.png, truth.csv (image, id, x, y, the corners OpenCV's board puts in
view) and poses.csv (image, rvec, tvec of sensor_T_target, the board's pose in the camera).
Needs opencv-python-headless and numpy. Run from this folder: python3 make_pictures.py
"""
import cv2
import numpy as np

SQUARES, SQUARE, MARKER = (7, 5), 0.04, 0.03
K = np.array([[600.0, 0, 320], [0, 600.0, 240], [0, 0, 1]])
POSES = [  # rotation vector (rad), translation (m)
    ((0.10, -0.15, 0.05), (-0.14, -0.10, 0.55)),
    ((-0.45, 0.20, 0.30), (-0.12, -0.08, 0.50)),
    ((0.35, 0.40, -0.20), (-0.16, -0.09, 0.60)),
    ((0.05, -0.55, 1.20), (0.02, -0.16, 0.52)),
]
PX_PER_SQUARE, MARGIN, SCALE = 200, 100, 4

board = cv2.aruco.CharucoBoard(SQUARES, SQUARE, MARKER, cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50))
size = (SQUARES[0] * PX_PER_SQUARE + 2 * MARGIN, SQUARES[1] * PX_PER_SQUARE + 2 * MARGIN)
drawing = board.generateImage(size, marginSize=MARGIN, borderBits=1)
# Board metres -> drawing pixels (pixel centres at integers).
to_drawing = np.array([[PX_PER_SQUARE / SQUARE, 0, MARGIN - 0.5], [0, PX_PER_SQUARE / SQUARE, MARGIN - 0.5], [0, 0, 1]])
corners = board.getChessboardCorners().astype(np.float64)

truth = ["image,id,x,y"]
poses = ["image,rx,ry,rz,tx,ty,tz"]
for n, (rvec, tvec) in enumerate(POSES, start=1):
    r, _ = cv2.Rodrigues(np.array(rvec))
    h_board = K @ np.column_stack([r[:, 0], r[:, 1], np.array(tvec)])  # board metres -> picture pixels
    # Picture pixel p (centre at integer) at SCALE x: q = SCALE (p + 0.5) - 0.5.
    fine = np.array([[SCALE, 0, (SCALE - 1) / 2], [0, SCALE, (SCALE - 1) / 2], [0, 0, 1]])
    h = fine @ h_board @ np.linalg.inv(to_drawing)
    big = cv2.warpPerspective(drawing, h, (640 * SCALE, 480 * SCALE), flags=cv2.INTER_LINEAR,
                              borderMode=cv2.BORDER_CONSTANT, borderValue=110)
    picture = cv2.resize(big.astype(np.float32), (640, 480), interpolation=cv2.INTER_AREA)
    picture = cv2.GaussianBlur(picture, (0, 0), 0.6)
    name = f"picture{n}.png"
    cv2.imwrite(name, np.clip(np.round(picture), 0, 255).astype(np.uint8))
    projected, _ = cv2.projectPoints(corners, np.array(rvec), np.array(tvec), K, None)
    for i, p in enumerate(projected.reshape(-1, 2)):
        if 5 <= p[0] <= 634 and 5 <= p[1] <= 474:
            truth.append(f"{name},{i},{float(p[0])!r},{float(p[1])!r}")
    poses.append(",".join([name] + [repr(float(v)) for v in list(rvec) + list(tvec)]))
with open("truth.csv", "w") as f:
    f.write("\n".join(truth) + "\n")
with open("poses.csv", "w") as f:
    f.write("\n".join(poses) + "\n")
