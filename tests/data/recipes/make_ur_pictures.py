"""Writes ur-pictures/: a folder of pictures and a UR pose export, as an eye-in-hand run on a UR arm
would leave them, for the README's second recipe.

The run is `handeye simulate` (12 stations, seed 7, robot noise 0.05° / 0.2 mm, the default camera
and a 9x6 chessboard of 25 mm squares). Its pictures are re-encoded as JPEG (quality 92, to keep
the repository small), renamed img1.jpg ... img12.jpg (numbered as a camera numbers them, so that
only a natural sort pairs them right), and its robot poses written as the pendant shows them:
millimetres and a rotation vector in radians, separated by spaces, with no image column.

    python tests/data/recipes/make_ur_pictures.py target/release/handeye
"""

import csv
import math
import pathlib
import shutil
import subprocess
import sys
import tempfile

import cv2

here = pathlib.Path(__file__).resolve().parent
out = here / "ur-pictures"
handeye = sys.argv[1]


def rotation_vector(w, x, y, z):
    """The axis times the angle of the unit quaternion w x y z (angle in [0, π])."""
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-15:
        return 0.0, 0.0, 0.0
    angle = 2 * math.atan2(s, w)
    return x / s * angle, y / s * angle, z / s * angle


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    subprocess.run(
        [handeye, "simulate", "--stations", "12", "--seed", "7", "--robot-rot-noise-deg", "0.05",
         "--robot-trans-noise-mm", "0.2", "--images", str(tmp / "pictures"), "--out", str(tmp / "stations.csv"),
         "--truth", str(tmp / "truth.json")],
        check=True,
    )
    if out.exists():
        shutil.rmtree(out)
    (out / "pictures").mkdir(parents=True)
    shutil.copy(tmp / "truth.json", out / "truth.json")
    rows = list(csv.DictReader(line for line in open(tmp / "stations.csv") if not line.startswith("#")))
    with open(out / "poses.txt", "w") as f:
        f.write("robot_x robot_y robot_z robot_rx robot_ry robot_rz\n")
        for k, row in enumerate(rows, start=1):
            picture = cv2.imread(str(tmp / row["image"]), cv2.IMREAD_GRAYSCALE)
            cv2.imwrite(str(out / "pictures" / f"img{k}.jpg"), picture, [cv2.IMWRITE_JPEG_QUALITY, 92])
            t = [float(row[f"robot_t{a}"]) * 1000 for a in "xyz"]
            r = rotation_vector(*(float(row[f"robot_q{a}"]) for a in "wxyz"))
            f.write(" ".join(f"{v:.4f}" for v in t) + " " + " ".join(f"{v:.6f}" for v in r) + "\n")
