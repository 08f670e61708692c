"""Seeds for the bag fuzz targets, written by an independent implementation (Python's rosbags), small
enough for their -max_len: `python fuzz/bag_seeds.py` writes them into fuzz/corpus/<target>/ (then
`fuzz/run.sh pack` keeps them). Needs rosbags and numpy."""
import os
import shutil
import sys
import tempfile

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

HERE = os.path.dirname(os.path.abspath(__file__))
MAGIC = {"mcap": b"\x89MCAP0\r\n", "ros1": b"#ROSBAG V2.0\n"}


def store(ros1):
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_JAZZY)
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    return ts


def header(ts, ns, frame, ros1):
    t = ts.types["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)
    H = ts.types["std_msgs/msg/Header"]
    return H(seq=0, stamp=t, frame_id=frame) if ros1 else H(stamp=t, frame_id=frame)


def tf(ts, ns, parent, child, xyz, q, ros1):
    T = ts.types
    return T["tf2_msgs/msg/TFMessage"](transforms=[T["geometry_msgs/msg/TransformStamped"](
        header=header(ts, ns, parent, ros1), child_frame_id=child,
        transform=T["geometry_msgs/msg/Transform"](
            translation=T["geometry_msgs/msg/Vector3"](x=xyz[0], y=xyz[1], z=xyz[2]),
            rotation=T["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])))])


def messages(ts, ros1):
    """One message of each type the readers decode: (type, message)."""
    T = ts.types
    h = header(ts, 10**9, "camera", ros1)
    info = dict(header=h, height=4, width=4, distortion_model="plumb_bob", binning_x=0, binning_y=0,
                roi=T["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0,
                                                          do_rectify=False))
    mats = dict(D=np.zeros(5), K=np.array([3.0, 0, 2, 0, 3, 2, 0, 0, 1]), R=np.eye(3).ravel(), P=np.zeros(12))
    info.update(mats if ros1 else {k.lower(): v for k, v in mats.items()})
    pose = T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=0.1, y=0.2, z=0.3),
                                       orientation=T["geometry_msgs/msg/Quaternion"](x=0, y=0, z=0, w=1))
    out = [
        ("tf2_msgs/msg/TFMessage", tf(ts, 10**9, "base", "tool", (0.1, 0.2, 0.3), (0, 0, 0, 1), ros1)),
        ("geometry_msgs/msg/TransformStamped", tf(ts, 10**9, "a", "b", (1, 2, 3), (0, 0, 0.6, 0.8), ros1).transforms[0]),
        ("geometry_msgs/msg/PoseStamped", T["geometry_msgs/msg/PoseStamped"](header=h, pose=pose)),
        ("sensor_msgs/msg/CameraInfo", T["sensor_msgs/msg/CameraInfo"](**info)),
        ("sensor_msgs/msg/JointState", T["sensor_msgs/msg/JointState"](
            header=h, name=["j1", "j2"], position=np.array([0.1, 0.2]), velocity=np.zeros(0), effort=np.zeros(0))),
        ("std_msgs/msg/String", T["std_msgs/msg/String"](data="<robot name='r'/>")),
    ]
    for enc, channels in [("mono8", 1), ("mono16", 2), ("rgb8", 3), ("bgr8", 3), ("rgba8", 4), ("bayer_rggb8", 1)]:
        out.append(("sensor_msgs/msg/Image", T["sensor_msgs/msg/Image"](
            header=h, height=4, width=4, encoding=enc, is_bigendian=0, step=4 * channels,
            data=np.arange(16 * channels, dtype=np.uint8))))
    png = bytes.fromhex("89504e470d0a1a0a0000000d4948445200000002000000020800000000577b5dc5000000"
                        "0e4944415478da63f8ff9fe1ff7f000be401fd3d7df7a20000000049454e44ae426082")
    out.append(("sensor_msgs/msg/CompressedImage", T["sensor_msgs/msg/CompressedImage"](
        header=h, format="png", data=np.frombuffer(png, dtype=np.uint8))))
    return out


def write_bag(kind, path, msgs, ros1, compression=None):
    ts = store(ros1)
    ser = ts.serialize_ros1 if ros1 else ts.serialize_cdr
    if ros1:
        w = Writer1(path)
        if compression:
            w.set_compression(compression)
    else:
        w = Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3)
    conns = {}
    with w:
        for topic, msgtype, ns, msg in msgs:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, msgtype, typestore=ts)
            w.write(conns[topic], ns, ser(msg, msgtype))


def bag_file(path):
    """The one storage file of a rosbag2 folder, or the ROS 1 file itself."""
    if os.path.isdir(path):
        return [os.path.join(path, f) for f in os.listdir(path) if not f.endswith(".yaml")][0]
    return path


def stop_and_go(ts, ros1):
    """`base` → `tool` at 30 Hz, stopping and turning, and a tracker `cam` → `tag` at 20 Hz."""
    msgs = []
    for k in range(75):
        t = k / 30
        a = 0.0 if t < 0.8 else min((t - 0.8) / 0.9, 1.0) * 0.6
        msgs.append(("/tf", "tf2_msgs/msg/TFMessage", int(t * 1e9),
                     tf(ts, int(t * 1e9), "base", "tool", (0.3 + a * 0.1, 0, 0.4), (np.sin(a / 2), 0, 0, np.cos(a / 2)), ros1)))
    for k in range(50):
        t = k / 20
        a = 0.0 if t < 0.8 else min((t - 0.8) / 0.9, 1.0) * 0.6
        msgs.append(("/tf", "tf2_msgs/msg/TFMessage", int(t * 1e9) + 1,
                     tf(ts, int(t * 1e9), "cam", "tag", (0, 0, 0.5 - a * 0.1), (0, np.sin(-a / 2), 0, np.cos(a / 2)), ros1)))
    msgs.sort(key=lambda m: m[2])
    return msgs


def main():
    corpus = os.path.join(HERE, "corpus")
    tmp = tempfile.mkdtemp()
    try:
        def keep(target, name, data):
            os.makedirs(os.path.join(corpus, target), exist_ok=True)
            with open(os.path.join(corpus, target, name), "wb") as f:
                f.write(data)

        for ros1 in (False, True):
            ts = store(ros1)
            for i, (msgtype, msg) in enumerate(messages(ts, ros1)):
                data = (ts.serialize_ros1 if ros1 else ts.serialize_cdr)(msg, msgtype)
                pick = ["tf2_msgs/msg/TFMessage", "geometry_msgs/msg/TransformStamped", "geometry_msgs/msg/PoseStamped",
                        "sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage", "sensor_msgs/msg/CameraInfo",
                        "sensor_msgs/msg/JointState", "std_msgs/msg/String"].index(msgtype) | (0x80 if ros1 else 0)
                keep("bag_messages", f"{'ros1' if ros1 else 'cdr'}-{i:02}", bytes([pick]) + bytes(data))
        for kind, ros1, comps in [("mcap", False, [None]), ("sqlite", False, [None]),
                                  ("ros1", True, [None, Writer1.CompressionFormat.BZ2, Writer1.CompressionFormat.LZ4])]:
            ts = store(ros1)
            # One type a bag: a schema each (MCAP and ROS 1 carry the full definitions) keeps them small.
            for i, (t, m) in enumerate(messages(ts, ros1)):
                for c in comps:
                    path = os.path.join(tmp, f"{kind}-{i}-{c}" + (".bag" if ros1 else ""))
                    write_bag(kind, path, [(f"/t{i}", t, 10**9 + i, m), (f"/t{i}", t, 10**9 + 9, m)], ros1, c)
                    data = open(bag_file(path), "rb").read()
                    if kind in MAGIC:
                        assert data.startswith(MAGIC[kind])
                        data = data[len(MAGIC[kind]):]
                    keep(f"bag_{kind}", f"{kind}-{i:02}-{c}", data)
        path = os.path.join(tmp, "stations")
        write_bag("mcap", path, stop_and_go(store(False), False), False)
        data = open(bag_file(path), "rb").read()
        keep("bag_stations", "stop-and-go", data[len(MAGIC["mcap"]):])
        rows = "\n".join(f"{k / 50:.3f},0.1,0.2,{0.3 + k * 1e-3:.4f},1,0,0,0" for k in range(20))
        keep("pose_stream", "robot", b"\x00time,robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n" + rows.encode())
        keep("pose_stream", "sensor", b"\x01time,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz\n"
             + rows.encode())
        for target in ("bag_mcap", "bag_ros1", "bag_sqlite", "bag_stations", "bag_messages", "pose_stream"):
            sizes = [os.path.getsize(os.path.join(corpus, target, f)) for f in os.listdir(os.path.join(corpus, target))]
            print(f"{target}: {len(sizes)} seeds, largest {max(sizes)} bytes", file=sys.stderr)
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
