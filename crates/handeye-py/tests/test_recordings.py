"""`handeye.read_bag` and `handeye bag` on bags written by an independent implementation: Python's
`rosbags` (rosbag2 MCAP and sqlite3, ROS 1 with bz2 and lz4 chunks), of a robot simulated here with
scipy (stop-and-go, tf at 250 Hz through a chain with a static joint) and pictures rendered here with
numpy and encoded with OpenCV, the sensor's clock a known offset behind the robot's."""
import json
import os

import numpy as np
import pytest

import handeye
from conftest import run

rosbags = pytest.importorskip("rosbags", reason="the independent bag writer, rosbags, is not installed")
cv2 = pytest.importorskip("cv2", reason="OpenCV (the pictures' PNG encoder) is not installed")
from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402
from scipy.spatial.transform import Rotation, Slerp  # noqa: E402

START_NS = 1_750_000_000_000_000_000
STOP_S, MOVE_S, TF_HZ = 0.6, 0.8, 250.0
TRUE_OFFSET_S = 0.023  # the sensor's clock is this far behind the robot's: robot time = stamp + offset
SQUARE, COLS, ROWS = 0.03, 8, 5
K = np.array([[300.0, 0, 160], [0, 300, 120], [0, 0, 1]])
WIDTH, HEIGHT = 320, 240


def pose(rotvec, t):
    m = np.eye(4)
    m[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    m[:3, 3] = t
    return m


X = pose([0.05, -0.1, 1.2], [0.03, -0.06, 0.08])  # gripper_T_sensor
BASE_T_TARGET = pose([0.0, 0.0, 0.3], [0.6, 0.1, 0.0])
BASE_T_LINK6_LINK = pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
LINK6_T_TOOL0 = pose([0.0, 0.0, 0.4], [0.0, 0.0, 0.05])  # the static joint the tf chain goes through
CENTRE = np.array([3.5 * SQUARE, 2.0 * SQUARE, 0.0])


def stops():
    """Where the robot stands: the sensor looks at the board's middle from 0.40–0.50 m, tilted in turn."""
    tilts = [(0.0, 0.0, 0.0), (0.35, 0.0, 0.4), (-0.3, 0.2, -0.5), (0.1, -0.35, 1.0), (0.25, 0.3, -1.2),
             (-0.2, -0.25, 0.7)]
    out = []
    for (a, b, c), d in zip(tilts, [0.45, 0.40, 0.50, 0.42, 0.48, 0.44]):
        r = Rotation.from_rotvec([a, b, 0]) * Rotation.from_rotvec([0, 0, c])
        sensor_T_target = np.eye(4)
        sensor_T_target[:3, :3] = r.as_matrix()
        sensor_T_target[:3, 3] = -(r.as_matrix() @ CENTRE) + [0.01, -0.01, d]
        # base_T_gripper · X · sensor_T_target = base_T_target
        out.append(BASE_T_TARGET @ np.linalg.inv(sensor_T_target) @ np.linalg.inv(X))
    return out


STOPS = stops()
DURATION_S = (STOP_S + MOVE_S) * (len(STOPS) - 1) + STOP_S


def robot_at(t):
    """base_T_gripper at robot time t (s from the start): still in each stop, a smooth (zero speed at
    both ends) SLERP and straight line between."""
    cycle = STOP_S + MOVE_S
    i = min(int(t // cycle), len(STOPS) - 1)
    u = t - i * cycle
    if u <= STOP_S or i == len(STOPS) - 1:
        return STOPS[i]
    s = (u - STOP_S) / MOVE_S
    s = s * s * (3 - 2 * s)
    a, b = STOPS[i], STOPS[i + 1]
    out = np.eye(4)
    out[:3, :3] = Slerp([0, 1], Rotation.from_matrix([a[:3, :3], b[:3, :3]]))(s).as_matrix()
    out[:3, 3] = (1 - s) * a[:3, 3] + s * b[:3, 3]
    return out


def stop_of(t):
    """The stop robot time t lies in, or None while the robot moves."""
    cycle = STOP_S + MOVE_S
    i = int(t // cycle)
    return i if i < len(STOPS) and t - i * cycle <= STOP_S else None


def render(sensor_T_target, rng):
    """The board as the camera sees it: 3 × 3 rays a pixel into the board's plane, shaded as a printed
    chessboard (one square beyond the corners, a white margin, a grey wall), with 1 grey level of noise."""
    n = 3
    u = (np.arange(WIDTH * n) + 0.5) / n - 0.5
    v = (np.arange(HEIGHT * n) + 0.5) / n - 0.5
    uu, vv = np.meshgrid(u, v)
    rays = np.stack([(uu - K[0, 2]) / K[0, 0], (vv - K[1, 2]) / K[1, 1], np.ones_like(uu)], axis=-1)
    target_T_sensor = np.linalg.inv(sensor_T_target)
    d = rays @ target_T_sensor[:3, :3].T
    o = target_T_sensor[:3, 3]
    lam = -o[2] / d[..., 2]
    qx, qy = o[0] + lam * d[..., 0], o[1] + lam * d[..., 1]
    i, j = np.floor(qx / SQUARE).astype(int) + 1, np.floor(qy / SQUARE).astype(int) + 1
    on_board = (i >= 0) & (i <= COLS) & (j >= 0) & (j <= ROWS)
    on_paper = (qx >= -1.5 * SQUARE) & (qx <= (COLS + 0.5) * SQUARE) & (qy >= -1.5 * SQUARE) & (qy <= (ROWS + 0.5) * SQUARE)
    grey = np.where(on_paper, 235.0, 110.0)
    grey = np.where(on_board, np.where((i + j) % 2 == 0, 20.0, 235.0), grey)
    grey = np.where(lam > 0, grey, 110.0)
    grey = grey.reshape(HEIGHT, n, WIDTH, n).mean(axis=(1, 3)) + rng.normal(0, 1.0, (HEIGHT, WIDTH))
    return np.clip(np.round(grey), 0, 255).astype(np.uint8)


class Recording:
    """The messages of one recording, in log order: (topic, log stamp ns, kind, payload)."""

    def __init__(self, sensor, camera_hz):
        rng = np.random.default_rng(11)
        self.sensor = sensor
        self.messages = []
        self.frames = []  # (stamp ns in the sensor's clock, robot time s, sensor_T_target as measured)
        gripper_T_link6 = np.linalg.inv(LINK6_T_TOOL0)
        for k in range(int(DURATION_S * TF_HZ) + 1):
            t = k / TF_HZ
            self.messages.append(("/tf", START_NS + round(t * 1e9), "tf",
                                  [("base_link", "link6", robot_at(t) @ gripper_T_link6)]))
        self.messages.append(("/tf_static", START_NS, "tf", [("link6", "tool0", LINK6_T_TOOL0)]))
        if sensor == "pictures":
            self.messages.append(("/camera/camera_info", START_NS, "info", None))
        k = 0
        while True:
            stamp_ns = START_NS + round(k * 1e9 / camera_hz)
            t = (stamp_ns - START_NS) / 1e9 + TRUE_OFFSET_S
            k += 1
            if t < 0:
                continue
            if t > DURATION_S:
                break
            seen = np.linalg.inv(X) @ np.linalg.inv(robot_at(t)) @ BASE_T_TARGET
            # Logged on arrival, 4 ms after it was taken, in the recorder's (the robot's) clock.
            log_ns = START_NS + round(t * 1e9) + 4_000_000
            if sensor == "pictures":
                self.frames.append((stamp_ns, t, seen))
                self.messages.append(("/camera/image_raw", log_ns, "image", (stamp_ns, render(seen, rng))))
            else:
                noisy = pose(rng.normal(0, np.radians(0.02), 3), rng.normal(0, 0.1e-3, 3)) @ seen
                self.frames.append((stamp_ns, t, noisy))
                self.messages.append(("/tf", log_ns, "tf_at", (stamp_ns, [("tracker", "marker", noisy)])))
        self.messages.sort(key=lambda m: m[1])


@pytest.fixture(scope="module")
def tracked():
    return Recording("tracker", 60.0)


@pytest.fixture(scope="module")
def pictured():
    return Recording("pictures", 15.0)


def stamp(ts, ns, ros1):
    t = ts.types["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
    if ros1:
        return ts.types["std_msgs/msg/Header"](seq=0, stamp=t, frame_id="")
    return ts.types["std_msgs/msg/Header"](stamp=t, frame_id="")


def header(ts, ns, frame, ros1):
    h = stamp(ts, ns, ros1)
    h.frame_id = frame
    return h


def tf_message(ts, ns, edges, ros1):
    T = ts.types
    out = []
    for parent, child, m in edges:
        x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
        out.append(T["geometry_msgs/msg/TransformStamped"](
            header=header(ts, ns, parent, ros1), child_frame_id=child,
            transform=T["geometry_msgs/msg/Transform"](
                translation=T["geometry_msgs/msg/Vector3"](x=m[0, 3], y=m[1, 3], z=m[2, 3]),
                rotation=T["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w))))
    return T["tf2_msgs/msg/TFMessage"](transforms=out)


def camera_info(ts, ros1):
    T = ts.types
    zeros5 = np.zeros(5)
    r = np.eye(3).ravel()
    p = np.array([K[0, 0], 0, K[0, 2], 0, 0, K[1, 1], K[1, 2], 0, 0, 0, 1, 0])
    roi = T["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0, do_rectify=False)
    fields = dict(header=header(ts, START_NS, "camera_optical_frame", ros1), height=HEIGHT, width=WIDTH,
                  distortion_model="plumb_bob", binning_x=0, binning_y=0, roi=roi)
    if ros1:
        fields.update(D=zeros5, K=K.ravel(), R=r, P=p)
    else:
        fields.update(d=zeros5, k=K.ravel(), r=r, p=p)
    return T["sensor_msgs/msg/CameraInfo"](**fields)


def image(ts, ns, grey, encoding, ros1):
    T = ts.types
    h = header(ts, ns, "camera_optical_frame", ros1)
    if encoding == "png":
        ok, png = cv2.imencode(".png", grey)
        assert ok
        return "sensor_msgs/msg/CompressedImage", T["sensor_msgs/msg/CompressedImage"](
            header=h, format="mono8; png compressed", data=png.ravel())
    if encoding == "bgr8":
        data = cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR)
    else:
        data = grey
    channels = 1 if data.ndim == 2 else data.shape[2]
    return "sensor_msgs/msg/Image", T["sensor_msgs/msg/Image"](
        header=h, height=HEIGHT, width=WIDTH, encoding=encoding, is_bigendian=0, step=WIDTH * channels,
        data=np.ascontiguousarray(data).ravel())


def write(recording, path, storage, encoding="mono8"):
    """The recording written by rosbags: `mcap` or `sqlite3` (rosbag2, a folder), or `bz2`/`lz4`
    (ROS 1, chunks so compressed)."""
    ros1 = storage in ("bz2", "lz4")
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_JAZZY)
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        # Noetic's store leaves tf2_msgs out: its one-line definition, as the package has it.
        ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    ser = ts.serialize_ros1 if ros1 else ts.serialize_cdr
    if ros1:
        w = Writer1(path)
        w.set_compression(Writer1.CompressionFormat.BZ2 if storage == "bz2" else Writer1.CompressionFormat.LZ4)
    else:
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        w = Writer2(path, version=9, storage_plugin=plugin)
    connections = {}

    def connection(topic, msgtype):
        if topic not in connections:
            connections[topic] = w.add_connection(topic, msgtype, typestore=ts)
        return connections[topic]

    with w:
        for topic, log_ns, kind, payload in recording.messages:
            if kind == "tf":
                msg, msgtype = tf_message(ts, log_ns, payload, ros1), "tf2_msgs/msg/TFMessage"
            elif kind == "tf_at":
                msg, msgtype = tf_message(ts, payload[0], payload[1], ros1), "tf2_msgs/msg/TFMessage"
            elif kind == "info":
                msg, msgtype = camera_info(ts, ros1), "sensor_msgs/msg/CameraInfo"
            else:
                msgtype, msg = image(ts, payload[0], payload[1], encoding, ros1)
                if encoding == "png":
                    topic = "/camera/image_raw/compressed"
            w.write(connection(topic, msgtype), log_ns, ser(msg, msgtype))
    return path


def true_solve(recording, stamps_s, **kw):
    """The solve on the true stations: the stops' own robot poses, with the sensor poses the recording
    measured at the stations' frames."""
    by_stamp = {ns: (t, seen) for ns, t, seen in recording.frames}
    robot, sensor = [], []
    for s in stamps_s:
        ns = min(by_stamp, key=lambda n: abs(n - s * 1e9))
        t, seen = by_stamp[ns]
        i = stop_of(t)
        assert i is not None, f"the frame at {s:.3f} s was taken while the robot moved"
        robot.append(STOPS[i])
        sensor.append(seen)
    return handeye.solve(np.array(robot), np.array(sensor), **kw)


def sigma_m(result):
    return np.array(result.uncertainty["translation_mm_1sigma"]) * 1e-3


def within_sigma(a, b):
    """X of `a` within 1σ (of `b`, the solve on the true stations) of X of `b`, in each axis."""
    d = np.abs(a.X[:3, 3] - b.X[:3, 3])
    assert np.all(d <= sigma_m(b)), (d, sigma_m(b))


TRACKER = dict(base_frame="base_link", gripper_frame="tool0", sensor_frame="tracker", tracked_frame="marker")


@pytest.mark.parametrize("storage", ["mcap", "sqlite3", "bz2", "lz4"])
def test_a_tracker_bag_gives_every_stop_its_offset_and_x(tmp_path, tracked, storage):
    path = write(tracked, str(tmp_path / ("rec.bag" if storage in ("bz2", "lz4") else "rec")), storage)
    r = handeye.read_bag(path, **TRACKER)
    report = r["report"]
    assert report["format"] == {"mcap": "rosbag2 (MCAP)", "sqlite3": "rosbag2 (sqlite3)"}.get(storage, "ROS 1 bag")
    assert report["offset_source"] == "estimated"
    assert abs(report["offset_s"] - TRUE_OFFSET_S) < 2e-3, report["offset_s"]
    # One station a stop, every stop, none while moving.
    seen_stops = [stop_of(s + TRUE_OFFSET_S - START_NS / 1e9) for s in r["stamps_s"]]
    assert sorted(seen_stops) == list(range(len(STOPS))), seen_stops
    assert report["moving"] > 0
    # The robot poses are the stops' own: the chain through the static joint, at the robot's time.
    for m, i in zip(r["base_T_gripper"], seen_stops):
        assert np.allclose(m, STOPS[i], atol=1e-9)
    got = handeye.solve(r["base_T_gripper"], r["sensor_T_target"])
    truth = true_solve(tracked, r["stamps_s"])
    within_sigma(got, truth)
    assert np.linalg.norm(got.X[:3, 3] - X[:3, 3]) < 1e-3


def test_the_command_reads_the_same_bag_as_python(cli, tmp_path, tracked):
    path = write(tracked, str(tmp_path / "rec"), "mcap")
    out = tmp_path / "out"
    code, stdout, stderr = run(cli, "bag", path, "--base-frame", "base_link", "--gripper-frame", "tool0",
                               "--sensor-frame", "tracker", "--tracked-frame", "marker", "--out-dir", str(out),
                               "--format", "json")
    assert code == 0, stderr
    from_cli = json.loads(stdout)
    from_py = handeye.read_bag(path, **TRACKER)["report"]
    for key in ("offset_s", "kept", "moving", "same_stop", "frames"):
        assert from_cli[key] == from_py[key], key
    stations = handeye.read_stations(str(out / "stations.csv"))
    assert len(stations[0]) == len(STOPS)
    # Solved at once, the ROS 2 transform joins the frames the recording names.
    code, stdout, stderr = run(cli, "bag", path, "--base-frame", "base_link", "--gripper-frame", "tool0",
                               "--sensor-frame", "tracker", "--tracked-frame", "marker", "--solve", "--format", "ros2")
    assert code == 0, stderr
    assert "--frame-id tool0 --child-frame-id tracker" in stdout, stdout
    # A given offset is applied, not estimated.
    r = handeye.read_bag(path, time_offset=TRUE_OFFSET_S, **TRACKER)
    assert r["report"]["offset_source"] == "given" and r["report"]["offset_s"] == TRUE_OFFSET_S


@pytest.mark.parametrize("storage", ["mcap", "sqlite3", "lz4"])
def test_a_listing_names_what_the_recording_holds(cli, tmp_path, tracked, storage):
    path = write(tracked, str(tmp_path / ("rec.bag" if storage == "lz4" else "rec")), storage)
    listing = handeye.list_bag(path)
    # What was written, counted here from the messages handed to rosbags.
    logged, stamped = {}, {}
    for topic, log_ns, kind, payload in tracked.messages:
        logged.setdefault(topic, []).append(log_ns)
        ns, edges = (log_ns, payload) if kind == "tf" else payload
        for parent, child, _ in edges:
            stamped.setdefault((parent, child, topic == "/tf_static"), []).append(ns)
    topics = {t["name"]: t for t in listing["topics"]}
    assert sorted(topics) == sorted(logged)
    for name, stamps in logged.items():
        t = topics[name]
        assert t["type"] == "tf2_msgs/msg/TFMessage" and t["messages"] == len(stamps)
        if len(stamps) > 1:
            assert t["rate_hz"] == pytest.approx((len(stamps) - 1) / ((stamps[-1] - stamps[0]) / 1e9), rel=1e-9)
    first = min(min(s) for s in logged.values()) / 1e9
    last = max(max(s) for s in logged.values()) / 1e9
    assert listing["span_s"] == pytest.approx([first, last], abs=1e-6)
    edges = {(e["parent"], e["child"], e["static"]): e for e in listing["tf"]}
    assert sorted(edges) == sorted(stamped)
    for key, stamps in stamped.items():
        e = edges[key]
        if key[2]:
            assert e["samples"] == 0 and e["span_s"] is None
        else:
            assert e["samples"] == len(stamps)
            assert e["span_s"] == pytest.approx([stamps[0] / 1e9, stamps[-1] / 1e9], abs=1e-6)
    assert listing["damage"] is None
    # The command's JSON is the same, key for key; its text shows the tree.
    code, stdout, stderr = run(cli, "bag", path, "--list", "--format", "json")
    assert code == 0, stderr
    assert json.loads(stdout) == listing
    code, stdout, stderr = run(cli, "bag", path, "--list")
    assert code == 0 and "    link6 (" in stdout and "      tool0 (static)" in stdout, stdout


def test_a_listing_of_what_is_not_a_bag_is_named(tmp_path):
    notes = tmp_path / "notes.bag"
    notes.write_text("hello")
    with pytest.raises(handeye.InputError, match="not a bag") as e:
        handeye.list_bag(str(notes))
    assert e.value.file == str(notes)
    with pytest.raises(handeye.InputError):
        handeye.list_bag(str(tmp_path / "missing.mcap"))


@pytest.mark.parametrize("storage,encoding", [("mcap", "mono8"), ("sqlite3", "png"), ("lz4", "bgr8")])
def test_a_picture_bag_gives_every_stop_its_offset_and_x(tmp_path, pictured, storage, encoding):
    path = write(pictured, str(tmp_path / ("rec.bag" if storage == "lz4" else "rec")), storage, encoding)
    topic = "/camera/image_raw/compressed" if encoding == "png" else "/camera/image_raw"
    out = tmp_path / "out"
    r = handeye.read_bag(path, base_frame="base_link", gripper_frame="tool0", image_topic=topic,
                         camera_info_topic="/camera/camera_info", target="chessboard:8x5:0.03", out_dir=str(out))
    report = r["report"]
    assert abs(report["offset_s"] - TRUE_OFFSET_S) < 2e-3, (report["offset_s"], report["offset_sigma_s"])
    seen_stops = [stop_of(s + TRUE_OFFSET_S - START_NS / 1e9) for s in r["stamps_s"]]
    assert sorted(seen_stops) == list(range(len(STOPS))), seen_stops
    assert np.allclose(r["camera"]["camera_matrix"], K)
    assert len(r["pictures"]) == len(STOPS) and r["pictures"][0].shape == (HEIGHT, WIDTH)
    # The pictures handed back are the ones in the bag (the frames' own stamps).
    by_stamp = {ns: seen for ns, _, seen in pictured.frames}
    for s, p in zip(r["stamps_s"], r["pictures"]):
        ns = min(by_stamp, key=lambda n: abs(n - s * 1e9))
        assert abs(ns - s * 1e9) < 1e3
        assert np.abs(p.astype(int) - render(by_stamp[ns], np.random.default_rng(0)).astype(int)).mean() < 2.0
    got = handeye.solve(r["stations_file"], target="chessboard:8x5:0.03", camera=r["camera_file"])
    # The true stations: the stops' robot poses with the same pictures.
    rows = []
    for s, i in zip(r["stamps_s"], seen_stops):
        ns = round(s * 1e9)
        rows.append((STOPS[i], f"frame{[k for k, (n, _, _) in enumerate(pictured.frames) if abs(n - ns) < 1e3][0] + 1:06}.png"))
    with open(out / "true.csv", "w") as f:
        f.write("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,image\n")
        for m, name in rows:
            x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
            f.write(",".join(f"{v:.12g}" for v in (*m[:3, 3], w, x, y, z)) + f",{name}\n")
    truth = handeye.solve(str(out / "true.csv"), target="chessboard:8x5:0.03", camera=r["camera_file"])
    within_sigma(got, truth)
    assert np.all(np.abs(got.X[:3, 3] - X[:3, 3]) < 3 * sigma_m(got) + 1e-4)


def test_recording_mistakes_are_named(tmp_path, tracked):
    path = write(tracked, str(tmp_path / "rec"), "mcap")
    with pytest.raises(handeye.InputError, match="nowhere"):
        handeye.read_bag(path, base_frame="base_link", gripper_frame="nowhere", sensor_frame="tracker",
                         tracked_frame="marker")
    with pytest.raises(ValueError, match="tracked_frame"):
        handeye.read_bag(path, base_frame="base_link", gripper_frame="tool0", sensor_frame="tracker")
    with pytest.raises(ValueError, match="time_offset"):
        handeye.read_bag(path, time_offset=100.0, **TRACKER)
    broken = tmp_path / "broken.mcap"
    broken.write_bytes(b"\x89MCAP0\r\n" + b"\x00" * 40)
    with pytest.raises(handeye.InputError) as e:
        handeye.read_bag(str(broken), **TRACKER)
    assert e.value.file == str(broken)
    with pytest.raises(handeye.InputError):
        handeye.read_bag(str(tmp_path / "missing.bag"), **TRACKER)
    out = tmp_path / "out"
    handeye.read_bag(path, out_dir=str(out), **TRACKER)
    with pytest.raises(handeye.HandEyeError, match="force=True"):
        handeye.read_bag(path, out_dir=str(out), **TRACKER)
    handeye.read_bag(path, out_dir=str(out), force=True, **TRACKER)
    link = tmp_path / "link"
    os.symlink(out, link)
    with pytest.raises(ValueError, match="symbolic link"):
        handeye.read_bag(path, out_dir=str(link), **TRACKER)


def test_streams_are_paired_with_their_offset(tmp_path, tracked):
    robot = tmp_path / "robot.csv"
    sensor = tmp_path / "sensor.csv"
    with open(robot, "w") as f:
        f.write("time,robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n")
        for k in range(int(DURATION_S * 125) + 1):
            t = k / 125
            m = robot_at(t)
            x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
            f.write(",".join(f"{v:.12g}" for v in (t, *m[:3, 3], w, x, y, z)) + "\n")
    with open(sensor, "w") as f:
        f.write("time,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz\n")
        for ns, _, m in tracked.frames:
            x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
            f.write(",".join(f"{v:.12g}" for v in ((ns - START_NS) / 1e9, *m[:3, 3], w, x, y, z)) + "\n")
    r = handeye.read_bag(robot_stream=str(robot), sensor_stream=str(sensor))
    assert r["report"]["format"] == "CSV streams"
    assert abs(r["report"]["offset_s"] - TRUE_OFFSET_S) < 2e-3
    seen_stops = [stop_of(s + TRUE_OFFSET_S) for s in r["stamps_s"]]
    assert sorted(seen_stops) == list(range(len(STOPS))), seen_stops
    with pytest.raises(ValueError, match="robot_stream"):
        handeye.read_bag(robot_stream=str(robot))


# A six-joint arm as a URDF, and its forward kinematics in numpy, as URDF defines them: each joint's
# origin (xyz, then roll-pitch-yaw) from its parent link, then a turn about its axis.
ARM = [  # (joint, parent, child, xyz, rpy, axis)
    ("shoulder", "base_link", "link1", (0, 0, 0.15), (0, 0, 0), (0, 0, 1)),
    ("upper", "link1", "link2", (0, 0.1, 0), (0, 1.5708, 0), (0, 1, 0)),
    ("elbow", "link2", "link3", (0.4, 0, 0), (0, 0, 0), (0, 1, 0)),
    ("wrist1", "link3", "link4", (0.35, 0, 0), (0, 0, 0.3), (0, 1, 0)),
    ("wrist2", "link4", "link5", (0, 0.09, 0), (0.2, 0, 0), (0, 0, 1)),
    ("wrist3", "link5", "tool0", (0, 0, 0.08), (0, 0, 0), (1, 0, 0)),
]


def arm_urdf():
    links = "".join(f'<link name="{n}"/>' for n in ["base_link"] + [j[2] for j in ARM] + ["finger"])
    joints = "".join(
        f'<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
        f'<origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
        f'<axis xyz="{" ".join(map(str, ax))}"/><limit lower="-6.3" upper="6.3" effort="1" velocity="1"/></joint>'
        for n, p, c, xyz, rpy, ax in ARM)
    finger = ('<joint name="finger_joint" type="prismatic"><parent link="tool0"/><child link="finger"/>'
              '<axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>')
    return f'<?xml version="1.0"?><robot name="arm">{links}{joints}{finger}</robot>'


def arm_fk(q):
    m = np.eye(4)
    for (_, _, _, xyz, rpy, axis), angle in zip(ARM, q):
        step = np.eye(4)
        step[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix() @ Rotation.from_rotvec(
            np.array(axis, float) * angle).as_matrix()
        step[:3, 3] = xyz
        m = m @ step
    return m


def joint_recording(tmp_path, ros1=False, with_urdf=True, drop_joint=None):
    """A robot posed only by its joint states (250 Hz, the names in the driver's order with a finger
    the chain does not have), its URDF on /robot_description, and a tracker at 60 Hz."""
    rng = np.random.default_rng(3)
    stops_q = [rng.uniform(-1.0, 1.0, 6) for _ in range(6)]
    cycle = STOP_S + MOVE_S
    duration = cycle * (len(stops_q) - 1) + STOP_S

    def q_at(t):
        i = min(int(t // cycle), len(stops_q) - 1)
        u = t - i * cycle
        if u <= STOP_S or i == len(stops_q) - 1:
            return stops_q[i]
        s = (u - STOP_S) / MOVE_S
        s = s * s * (3 - 2 * s)
        return (1 - s) * stops_q[i] + s * stops_q[i + 1]

    # The target a metre in front, the sensor on the flange.
    base_T_target = pose([0.0, 0.0, 0.3], [0.5, 0.2, 0.3])
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_JAZZY)
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    ser = ts.serialize_ros1 if ros1 else ts.serialize_cdr
    T = ts.types
    names = ["wrist3", "finger_joint", "shoulder", "upper", "elbow", "wrist1", "wrist2"]
    names = [n for n in names if n != drop_joint]
    order = {"shoulder": 0, "upper": 1, "elbow": 2, "wrist1": 3, "wrist2": 4, "wrist3": 5}
    messages = []
    for k in range(int(duration * 250) + 1):
        t = k / 250
        q = q_at(t)
        ns = START_NS + round(t * 1e9)
        positions = np.array([q[order[n]] if n in order else 0.02 for n in names])
        msg = T["sensor_msgs/msg/JointState"](header=header(ts, ns, "", ros1), name=names, position=positions,
                                              velocity=np.zeros(0), effort=np.zeros(0))
        messages.append(("/joint_states", "sensor_msgs/msg/JointState", ns, msg))
    if with_urdf:
        messages.append(("/robot_description", "std_msgs/msg/String", START_NS, T["std_msgs/msg/String"](data=arm_urdf())))
    frames = []
    k = 0
    while True:
        stamp_ns = START_NS + round(k * 1e9 / 60)
        t = (stamp_ns - START_NS) / 1e9 + TRUE_OFFSET_S
        k += 1
        if t > duration:
            break
        seen = np.linalg.inv(X) @ np.linalg.inv(arm_fk(q_at(t))) @ base_T_target
        frames.append((stamp_ns, t, seen))
        messages.append(("/tf", "tf2_msgs/msg/TFMessage", START_NS + round(t * 1e9) + 3_000_000,
                         tf_message(ts, stamp_ns, [("tracker", "marker", seen)], ros1)))
    messages.sort(key=lambda m: m[2])
    path = str(tmp_path / ("joints.bag" if ros1 else "joints"))
    w = Writer1(path) if ros1 else Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP)
    conns = {}
    with w:
        for topic, msgtype, ns, msg in messages:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, msgtype, typestore=ts)
            w.write(conns[topic], ns, ser(msg, msgtype))
    return path, stops_q, frames


@pytest.mark.parametrize("ros1", [False, True])
def test_joint_states_pose_the_robot_through_the_recordings_urdf(tmp_path, ros1):
    path, stops_q, frames = joint_recording(tmp_path, ros1)
    r = handeye.read_bag(path, joint_states="/joint_states", **TRACKER)
    assert abs(r["report"]["offset_s"] - TRUE_OFFSET_S) < 2e-3, r["report"]["offset_s"]
    cycle = STOP_S + MOVE_S
    seen_stops = [int((s + TRUE_OFFSET_S - START_NS / 1e9) // cycle) for s in r["stamps_s"]]
    assert sorted(seen_stops) == list(range(len(stops_q))), seen_stops
    for m, i in zip(r["base_T_gripper"], seen_stops):
        assert np.allclose(m, arm_fk(stops_q[i]), atol=1e-9), (m, arm_fk(stops_q[i]))
    got = handeye.solve(r["base_T_gripper"], r["sensor_T_target"])
    assert np.linalg.norm(got.X[:3, 3] - X[:3, 3]) < 1e-6
    # The same URDF named as a file gives the same stations.
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(arm_urdf())
    again = handeye.read_bag(path, joint_states="/joint_states", kinematics=str(urdf), **TRACKER)
    assert np.allclose(again["base_T_gripper"], r["base_T_gripper"], atol=1e-12)


def test_joint_state_mistakes_are_named(tmp_path, cli):
    path, _, _ = joint_recording(tmp_path, drop_joint="elbow")
    with pytest.raises(handeye.InputError, match="no position for joint 'elbow'"):
        handeye.read_bag(path, joint_states="/joint_states", **TRACKER)
    other = tmp_path / "other"
    other.mkdir()
    path, _, _ = joint_recording(other, with_urdf=False)
    with pytest.raises(handeye.InputError, match="no URDF on /robot_description"):
        handeye.read_bag(path, joint_states="/joint_states", **TRACKER)
    code, _, stderr = run(cli, "bag", path, "--base-frame", "base_link", "--gripper-frame", "tool0",
                          "--sensor-frame", "tracker", "--tracked-frame", "marker", "--joint-states",
                          "/joint_states", "--solve")
    assert code == 1 and "no URDF on /robot_description" in stderr, stderr
    # The base→tool0 chain is not in tf at all: without --joint-states the tree is listed.
    code, _, stderr = run(cli, "bag", path, "--base-frame", "base_link", "--gripper-frame", "tool0",
                          "--sensor-frame", "tracker", "--tracked-frame", "marker", "--solve")
    assert code == 1 and "tracker" in stderr, stderr
    with pytest.raises(ValueError, match="joint_states"):
        handeye.read_bag(path, robot_model="ur5e", **TRACKER)


@pytest.mark.parametrize("mocap", ["mocap", "mocap; rm -rf ~"])
def test_pose_topics_pose_the_robot_and_the_tracker(tmp_path, tracked, cli, mocap):
    """A driver's tool pose and a motion-capture body, each a PoseStamped topic (no tf at all); a
    frame name the recording holds that a shell or ROS would misread is not printed."""
    ts = get_typestore(Stores.ROS2_JAZZY)
    T = ts.types

    def pose_stamped(ns, frame, m):
        x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
        return T["geometry_msgs/msg/PoseStamped"](header=header(ts, ns, frame, False), pose=T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=m[0, 3], y=m[1, 3], z=m[2, 3]),
            orientation=T["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)))

    messages = []
    for k in range(int(DURATION_S * 250) + 1):
        ns = START_NS + round(k / 250 * 1e9)
        messages.append(("/ur/tcp_pose", ns, pose_stamped(ns, "base", robot_at(k / 250))))
    for stamp_ns, t, seen in tracked.frames:
        messages.append(("/mocap/board/pose", START_NS + round(t * 1e9) + 3_000_000,
                         pose_stamped(stamp_ns, mocap, seen)))
    messages.sort(key=lambda m: m[1])
    path = str(tmp_path / "poses")
    conns = {}
    with Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        for topic, ns, msg in messages:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, "geometry_msgs/msg/PoseStamped", typestore=ts)
            w.write(conns[topic], ns, ts.serialize_cdr(msg, "geometry_msgs/msg/PoseStamped"))
    r = handeye.read_bag(path, robot_pose_topic="/ur/tcp_pose", sensor_pose_topic="/mocap/board/pose")
    assert abs(r["report"]["offset_s"] - TRUE_OFFSET_S) < 2e-3, r["report"]["offset_s"]
    seen_stops = [stop_of(s + TRUE_OFFSET_S - START_NS / 1e9) for s in r["stamps_s"]]
    assert sorted(seen_stops) == list(range(len(STOPS))), seen_stops
    for m, i in zip(r["base_T_gripper"], seen_stops):
        assert np.allclose(m, STOPS[i], atol=1e-9)
    within_sigma(handeye.solve(r["base_T_gripper"], r["sensor_T_target"]), true_solve(tracked, r["stamps_s"]))
    code, stdout, stderr = run(cli, "bag", path, "--robot-pose-topic", "/ur/tcp_pose", "--sensor-pose-topic",
                               "/mocap/board/pose", "--gripper-frame", "tool0", "--solve", "--format", "ros2")
    assert code == 0, stderr
    if mocap == "mocap":
        assert "--frame-id tool0 --child-frame-id mocap" in stdout, stdout
    else:
        assert "rm -rf" not in stdout and "--child-frame left at its default" in stderr, (stdout, stderr)
    with pytest.raises(handeye.InputError, match="no poses on /nothing"):
        handeye.read_bag(path, robot_pose_topic="/nothing", sensor_pose_topic="/mocap/board/pose")
