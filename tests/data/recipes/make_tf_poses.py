"""Writes tf-poses.csv: MoveIt Calibration's eye-to-hand recording (tests/data/moveit-eye-to-hand, its
SOURCE.md says where from and its licence) as a tf2 script records it, for the README's first recipe:
each pose as ROS gives a geometry_msgs/Transform, translation x y z then quaternion x y z w. The
numbers are the recording's; only their order changes (w moves last).

    python tests/data/recipes/make_tf_poses.py
"""

import csv
import pathlib

here = pathlib.Path(__file__).resolve().parent
source = here.parent / "moveit-eye-to-hand" / "stations.csv"
rows = list(csv.DictReader(line for line in open(source) if not line.startswith("#")))
columns = [f"{side}_{c}" for side in ("robot", "sensor") for c in ("tx", "ty", "tz", "q1", "q2", "q3", "q4")]
with open(here / "tf-poses.csv", "w") as f:
    f.write("# base_T_tool0 = lookup_transform('base_link', 'tool0') and camera_T_board = lookup_transform(\n")
    f.write("# 'camera_color_optical_frame', 'board'), x y z and qx qy qz qw as tf2 gives them (MoveIt's recording)\n")
    f.write(",".join(columns) + "\n")
    for r in rows:
        values = []
        for side in ("robot", "sensor"):
            values += [r[f"{side}_t{a}"] for a in "xyz"] + [r[f"{side}_q{a}"] for a in "xyzw"]
        f.write(",".join(values) + "\n")
