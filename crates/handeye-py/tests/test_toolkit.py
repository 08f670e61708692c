"""The toolkit from Python: the same answers and the same JSON as the `handeye` command, the shared
recordings read and round-tripped, and the exceptions."""
import json
import os
import re

import numpy as np
import pytest

import handeye
from conftest import data, run

RECORDINGS = [
    ("moveit-eye-to-hand/stations.csv", "eye-to-hand"),
    ("camodocal-eye-to-hand/stations.csv", "eye-to-hand"),
    ("moveit-eye-to-hand/stations.csv", "eye-in-hand"),
]


def as_python(text):
    """The command line's output with each spelled fix, `(fix: --setup eye-to-hand)`, as Python spells
    it, `(fix: setup='eye-to-hand')`: the only words in which the two reports differ."""
    def spelled(m):
        words = m.group(1).split()
        pairs = zip(words[0::2], words[1::2])
        return "(fix: " + " ".join(f"{flag[2:].replace('-', '_')}='{value}'" for flag, value in pairs) + ")"
    return re.sub(r"\(fix: ([^)]*)\)", spelled, text)


@pytest.mark.parametrize("path,setup", RECORDINGS)
@pytest.mark.parametrize("method", ["ml", "tsai", "shah"])
def test_json_equals_the_commands(cli, path, setup, method):
    # The wrong-setup run is refused as undetermined unless allowed, by both (see below).
    code, out, err = run(cli, "solve", data(path), "--setup", setup, "--method", method, "--format", "json",
                         "--allow-undetermined")
    assert code == 0, err
    out = as_python(out)
    from_file = handeye.solve(data(path), setup=setup, method=method, allow_undetermined=True)
    assert from_file.to_json() == out
    assert from_file.to_dict() == json.loads(out)
    # From the arrays the file holds, the same report (stations numbered as its rows).
    robot, sensor = handeye.read_stations(data(path))
    from_arrays = handeye.solve(robot, sensor, setup=setup, method=method, allow_undetermined=True)
    assert from_arrays.to_dict() == json.loads(out)
    assert np.array_equal(from_arrays.X, np.array(json.loads(out)["transform"]["matrix"]))


def test_undetermined_answers_are_refused_as_the_command_refuses_them(cli):
    # The eye-to-hand recording solved as eye-in-hand: the command exits 3 and prints no transform.
    path = data("moveit-eye-to-hand/stations.csv")
    code, out, err = run(cli, "solve", path, "--setup", "eye-in-hand")
    assert code == 3 and out == ""
    with pytest.raises(handeye.DegenerateMotionError, match="allow_undetermined=True"):
        handeye.solve(path, setup="eye-in-hand")
    robot, sensor = handeye.read_stations(path)
    with pytest.raises(handeye.DegenerateMotionError):
        handeye.solve(robot, sensor, setup="eye-in-hand")
    # The drop-in too, where cv2 answers with no warning.
    R_g, t_g = robot[:, :3, :3], robot[:, :3, 3]
    R_c, t_c = sensor[:, :3, :3], sensor[:, :3, 3]
    with pytest.raises(handeye.DegenerateMotionError):
        handeye.calibrate_hand_eye(R_g, t_g, R_c, t_c)
    R, t = handeye.calibrate_hand_eye(R_g, t_g, R_c, t_c, allow_undetermined=True)
    assert np.all(np.isfinite(R)) and R.shape == (3, 3)
    # The limits are the caller's: loose enough, the answer is returned; a bad limit is refused.
    loose = handeye.solve(path, setup="eye-in-hand", max_rot_sigma_deg=45, max_trans_sigma_mm=1000)
    assert loose.uncertainty is not None
    with pytest.raises(ValueError, match="max_trans_sigma_mm"):
        handeye.solve(path, setup="eye-to-hand", max_trans_sigma_mm=-1)
    # The right setup passes the default limits.
    assert handeye.solve(path, setup="eye-to-hand").X.shape == (4, 4)


def test_result_attributes(cli):
    result = handeye.solve(data("moveit-eye-to-hand/stations.csv"), setup="eye-to-hand")
    report = result.to_dict()
    assert result.X.shape == (4, 4) and result.target.shape == (4, 4)
    assert result.method == "ml"
    assert result.uncertainty == report["uncertainty"]
    assert len(result.uncertainty["covariance"]) == 6
    assert result.outliers == report["outliers"]
    assert result.residuals["rms_translation_mm"] == report["residuals"]["rms_translation_mm"]
    assert result.diagnostics["uniqueness"] == report["diagnostics"]["uniqueness"]
    assert result.noise["estimated"] is True
    # A closed form has no uncertainty.
    assert handeye.solve(data("moveit-eye-to-hand/stations.csv"), setup="eye-to-hand", method="park").uncertainty is None


def unspelled(report):
    """A check report with each message's spelled fix taken off: the command line spells it as a
    flag, Python as a keyword; the `fix` lists themselves must agree."""
    out = json.loads(json.dumps(report))
    for f in out["findings"]:
        f["message"] = f["message"].split(" (fix: ")[0]
    return out


def test_check_equals_the_commands(cli):
    code, out, err = run(cli, "check", data("moveit-eye-to-hand/stations.csv"), "--format", "json")
    assert code == 0, err
    c = handeye.check(data("moveit-eye-to-hand/stations.csv"))
    assert unspelled(c.to_dict()) == unspelled(json.loads(out))
    assert c.verdict == json.loads(out)["verdict"]
    assert isinstance(c.findings, list)
    robot, sensor = handeye.read_stations(data("moveit-eye-to-hand/stations.csv"))
    assert unspelled(handeye.check(robot, sensor).to_dict()) == unspelled(json.loads(out))
    # Eye-to-hand data checked as eye-in-hand: the setup is named, with its fix as each front end
    # spells it, and no station is advised.
    first = c.findings[0]
    assert first["kind"] == "setup-mismatch" and first["fix"] == [{"option": "setup", "value": "eye-to-hand"}]
    assert first["message"].endswith("(fix: setup='eye-to-hand')")
    assert json.loads(out)["findings"][0]["message"].endswith("(fix: --setup eye-to-hand)")
    assert c.next_motion is None
    assert repr(c) == "<handeye.Check verdict fail: setup-mismatch>"


@pytest.mark.parametrize("path", ["moveit-eye-to-hand/stations.csv", "camodocal-eye-to-hand/stations.csv"])
def test_read_stations_round_trips(tmp_path, path):
    robot, sensor = handeye.read_stations(data(path))
    assert robot.shape == sensor.shape and robot.shape[1:] == (4, 4) and robot.dtype == np.float64
    assert np.allclose(robot[:, 3], [0, 0, 0, 1]) and np.allclose(sensor[:, 3], [0, 0, 0, 1])
    # Written as 4×4 matrices with another convention, read back the same.
    names = [f"m{i}{j}" for i in range(1, 5) for j in range(1, 5)]
    header = ",".join([f"robot_{n}" for n in names] + [f"sensor_{n}" for n in names])
    rows = [",".join(repr(float(v)) for v in np.concatenate([r.ravel(), s.ravel()])) for r, s in zip(robot, sensor)]
    out = tmp_path / "matrices.csv"
    out.write_text(header + "\n" + "\n".join(rows) + "\n")
    r2, s2 = handeye.read_stations(out, robot_rotation="matrix4", sensor_rotation="matrix4")
    assert np.abs(r2 - robot).max() < 1e-12 and np.abs(s2 - sensor).max() < 1e-12
    # And in millimetres.
    mm = tmp_path / "mm.csv"
    scaled = [np.concatenate([np.r_[r[:3, :3].ravel()], r[:3, 3] * 1e3, s[:3, :3].ravel(), s[:3, 3] * 1e3]) for r, s in zip(robot, sensor)]
    cols = [f"_r{i}{j}" for i in range(1, 4) for j in range(1, 4)]
    header = ",".join([f"robot{c}" for c in cols] + ["robot_tx", "robot_ty", "robot_tz"] + [f"sensor{c}" for c in cols] + ["sensor_tx", "sensor_ty", "sensor_tz"])
    mm.write_text(header + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in scaled) + "\n")
    r3, s3 = handeye.read_stations(mm, robot_rotation="matrix3", sensor_rotation="matrix3", units="mm")
    assert np.abs(r3 - robot).max() < 1e-12 and np.abs(s3 - sensor).max() < 1e-12


def test_simulate_gives_the_truth():
    robot, sensor, truth = handeye.simulate(15, seed=9, setup="eye-to-hand")
    assert truth["setup"] == "eye-to-hand" and truth["stations"] == 15
    x = handeye.solve(robot, sensor, setup="eye-to-hand").X
    assert np.abs(x - np.array(truth["transform"]["matrix"])).max() < 1e-9
    _, _, noisy = handeye.simulate(20, seed=9, outliers=0.2, rot_noise_deg=0.1, trans_noise_mm=1)
    assert len(noisy["outliers"]) == 4


def test_file_errors_carry_file_and_line(tmp_path, cli):
    bad = tmp_path / "bad.csv"
    text = open(data("moveit-eye-to-hand/stations.csv")).read().splitlines()
    fields = text[3].split(",")
    fields[0] = "x"
    text[3] = ",".join(fields)
    bad.write_text("\n".join(text) + "\n")
    code, _, err = run(cli, "solve", str(bad), "--setup", "eye-to-hand")
    assert code == 1
    with pytest.raises(handeye.InputError) as e:
        handeye.solve(bad, setup="eye-to-hand")
    assert str(e.value) == err.strip().removeprefix("handeye: ")
    assert e.value.file == str(bad) and e.value.line == 4
    with pytest.raises(handeye.InputError) as e:
        handeye.read_stations(tmp_path / "missing.csv")
    assert e.value.file.endswith("missing.csv")


def test_array_errors():
    robot, sensor, _ = handeye.simulate(6, seed=2)
    with pytest.raises(handeye.InputError, match=r"robot_poses: expected N 4×4 poses"):
        handeye.solve(robot[:, :3, :3], sensor)
    with pytest.raises(handeye.InputError, match="robot_poses has 6 poses and sensor_poses 5"):
        handeye.solve(robot, sensor[:5])
    skewed = robot.copy()
    skewed[1, 3, 0] = 0.5
    with pytest.raises(handeye.InputError, match=r"robot_poses\[1\]: the bottom row"):
        handeye.solve(skewed, sensor)
    nan = sensor.copy()
    nan[3, 0, 3] = np.nan
    with pytest.raises(handeye.InputError, match=r"sensor_poses\[3\] contains a non-finite number"):
        handeye.solve(robot, nan)
    scaled = robot.copy()
    scaled[2, :3, :3] *= 2
    with pytest.raises(handeye.InputError, match=r"robot_poses\[2\] is not a rotation matrix"):
        handeye.solve(scaled, sensor)
    with pytest.raises(ValueError, match="sensor_poses is needed"):
        handeye.solve(robot)
    with pytest.raises(ValueError, match="eye-on-hand"):
        handeye.solve(robot, sensor, setup="eye-on-hand")
    with pytest.raises(ValueError, match="rot_noise_deg: '-1' is out of range: a rotation noise σ is above 0"):
        handeye.solve(robot, sensor, rot_noise_deg=-1)
    with pytest.raises(ValueError, match="robot_format: 'yaskawa' is not a robot format"):
        handeye.read_stations(data("moveit-eye-to-hand/stations.csv"), robot_format="yaskawa")


def test_degenerate_motions_raise_what_the_command_says(cli, tmp_path):
    robot, sensor, _ = handeye.simulate(2, seed=1)
    with pytest.raises(handeye.DegenerateMotionError, match="at least 3 are needed"):
        handeye.solve(robot, sensor)
    assert issubclass(handeye.DegenerateMotionError, handeye.HandEyeError)
    assert issubclass(handeye.HandEyeError, ValueError)


def test_pictures_through_solve_detect_and_calibrate_camera(cli):
    stations = data("opencv-stereo-chessboard", "stations.csv")
    camera = data("opencv-stereo-chessboard", "right_intrinsics.yml")
    board = "chessboard:9x6:0.025"
    code, out, err = run(cli, "solve", stations, "--target", board, "--camera", camera, "--format", "json")
    assert code == 0, err
    result = handeye.solve(stations, target=board, camera=camera)
    assert result.to_dict() == json.loads(out)
    found = handeye.detect(stations, target=board, camera=camera)
    assert len(found) == 13 and all(f["detected"] for f in found)
    assert found[0]["pixels"].shape == (54, 2) and found[0]["ids"] == list(range(54))
    assert found[0]["sensor_T_target"].shape == (4, 4)
    left = [data("opencv-stereo-chessboard", f"left{k:02d}.jpg") for k in (1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14)]
    cam = handeye.calibrate_camera(left, target=board)
    assert cam["camera_matrix"].shape == (3, 3) and cam["dist_coeffs"].shape == (5,)
    assert 0.1 < cam["rms"] < 0.3 and abs(cam["camera_matrix"][0, 0] - 533.2) < 1.0
    with pytest.raises(handeye.PictureError, match="only 0 of 13 images show a usable board"):
        handeye.solve(stations, target="charuco:7x5:0.04:0.03:DICT_4X4_50", calibrate_camera=True)
    with pytest.raises(ValueError, match="target needs the camera"):
        handeye.solve(stations, target=board)
    with pytest.raises(ValueError, match="no dictionary"):
        handeye.solve(stations, target="charuco:7x5:0.04:0.03:DICT_9X9_1", calibrate_camera=True)


def test_the_gil_is_released_while_solving():
    """Another Python thread keeps running while a long solve runs: the gaps between its steps stay
    far shorter than the solve (held, the GIL would stop it for the whole call)."""
    import threading
    import time

    robot, sensor, _ = handeye.simulate(400, seed=5, rot_noise_deg=0.1, trans_noise_mm=1.0)
    start = time.perf_counter()
    handeye.solve(robot, sensor, method="tsai")  # every one of the 79,800 station pairs
    alone = time.perf_counter() - start
    assert alone > 0.02, f"the solve took {alone * 1e3:.1f} ms, too short to tell"

    worker = threading.Thread(target=lambda: handeye.solve(robot, sensor, method="tsai"))
    steps = []
    worker.start()
    while worker.is_alive():
        steps.append(time.perf_counter())
        time.sleep(0.0005)
    worker.join()
    gaps = np.diff(steps) if len(steps) > 1 else np.array([alone])
    assert len(steps) > 5 and gaps.max() < alone / 3, (len(steps), gaps.max(), alone)


def test_subpix_window_reproduces_opencvs_corners_and_calibration():
    """`subpix_window=11` places the corners as cv2.cornerSubPix with winSize (11, 11) does (the
    oracle runs here, from cv2's own findChessboardCorners seeds), and calibrate_camera on them
    gives cv2.calibrateCamera's camera."""
    cv2 = pytest.importorskip("cv2")
    stations = data("opencv-stereo-chessboard", "stations.csv")
    camera = data("opencv-stereo-chessboard", "right_intrinsics.yml")
    board = "chessboard:9x6:0.025"
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    found = handeye.detect(stations, target=board, camera=camera, subpix_window=11)
    default = handeye.detect(stations, target=board, camera=camera)
    worst, worst_default = 0.0, 0.0
    for f, d in zip(found, default):
        grey = cv2.imread(data("opencv-stereo-chessboard", f["image"]), cv2.IMREAD_GRAYSCALE)
        ok, seeds = cv2.findChessboardCorners(grey, (9, 6))
        assert ok
        theirs = cv2.cornerSubPix(grey, seeds, (11, 11), (-1, -1), criteria).reshape(-1, 2)
        # cv2 numbers the board from either end; ours puts corner 0 at the black square.
        if np.linalg.norm(theirs[0] - f["pixels"][0]) > np.linalg.norm(theirs[-1] - f["pixels"][0]):
            theirs = theirs[::-1]
        worst = max(worst, np.abs(f["pixels"] - theirs).max())
        worst_default = max(worst_default, np.abs(d["pixels"] - theirs).max())
    assert worst < 0.05, worst
    assert worst_default > 1.0, worst_default

    left = [data("opencv-stereo-chessboard", f"left{k:02d}.jpg") for k in (1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14)]
    obj = np.zeros((54, 3), np.float32)
    obj[:, :2] = np.mgrid[0:9, 0:6].T.reshape(-1, 2) * 0.025
    corners = []
    for p in left:
        grey = cv2.imread(p, cv2.IMREAD_GRAYSCALE)
        ok, seeds = cv2.findChessboardCorners(grey, (9, 6))
        corners.append(cv2.cornerSubPix(grey, seeds, (11, 11), (-1, -1), criteria))
    rms, k, _, _, _ = cv2.calibrateCamera([obj] * len(corners), corners, (640, 480), None, None)
    ours = handeye.calibrate_camera(left, target=board, subpix_window=11)
    assert np.abs(ours["camera_matrix"] - k).max() < 0.05, (ours["camera_matrix"], k)
    assert abs(ours["rms"] - rms) < 1e-3
    with pytest.raises(ValueError, match="subpix_window: '0' is out of range"):
        handeye.calibrate_camera(left, target=board, subpix_window=0)


def test_the_robot_noise_is_estimated_and_reported_as_the_command_reports_it(tmp_path, cli):
    """Issue 17: robot poses off by 0.1° / 0.5 mm, the sensor nearly exact: `result.noise` names the
    robot as the limit, its rotation noise near the truth (over 8 seeds, the mean within 15 %), and
    the translation noise said to be inseparable from the sensor's at the pose level; the command
    prints the same block for the same stations."""
    estimates = []
    for seed in range(8):
        robot, sensor, _ = handeye.simulate(30, seed=seed, rot_noise_deg=0.02, trans_noise_mm=0.1,
                                            robot_rot_noise_deg=0.1, robot_trans_noise_mm=0.5)
        noise = handeye.solve(robot, sensor).noise
        assert noise["robot_estimated"] and noise["robot_rot_separable"]
        assert not noise["robot_trans_separable"] and noise["robot_trans_mm"] == 0.0
        assert noise["limited_by"] in ("robot", "both") and noise["robot_share_rot"] > 0.5
        estimates.append(noise["robot_rot_deg"])
    assert abs(np.mean(estimates) / 0.1 - 1) < 0.15, estimates
    stations = tmp_path / "stations.csv"
    code, out, err = run(cli, "simulate", "--stations", "30", "--seed", "3", "--rot-noise-deg", "0.02",
                         "--trans-noise-mm", "0.1", "--robot-rot-noise-deg", "0.1", "--robot-trans-noise-mm", "0.5",
                         "--out", str(stations))
    assert code == 0, err
    code, out, err = run(cli, "solve", str(stations), "--format", "json")
    assert code == 0, err
    assert json.loads(out)["noise"] == handeye.solve(stations).noise
    # Given, the robot's noise is used as given and not estimated.
    given = handeye.solve(stations, robot_rot_noise_deg=0.1, robot_trans_noise_mm=0.5).noise
    assert not given["robot_estimated"] and given["robot_rot_deg"] == pytest.approx(0.1)


def test_the_first_guesses_work(tmp_path, cli):
    """solve(path, robot_model="ur5e") is what a user tries first; robot_units= reads a pendant's mm
    beside a camera's m; images= pairs a folder of pictures; repr() says what a result holds."""
    joints = data("kinematics", "ur5e-joints.csv")
    by_model = handeye.solve(joints, robot_model="ur5e", angles="deg")
    by_kinematics = handeye.solve(joints, robot_joints=handeye.Kinematics(robot_model="ur5e"), angles="deg")
    np.testing.assert_allclose(by_model.X, by_kinematics.X, atol=1e-15)
    with pytest.raises(ValueError, match="robot_joints= and robot_model= both"):
        handeye.solve(joints, robot_model="ur5e", robot_joints=handeye.Kinematics(robot_model="ur5e"))
    with pytest.raises(ValueError, match="robot_units"):
        handeye.solve(joints, robot_model="ur5e", robot_units="furlongs")

    # The robot's translations in mm, the sensor's in m.
    robot, sensor = handeye.read_stations(data("moveit-eye-to-hand/stations.csv"))
    with open(data("moveit-eye-to-hand/stations.csv")) as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    scaled = [lines[0]]
    for line in lines[1:]:
        v = line.split(",")
        for k, name in enumerate(header):
            if name in ("robot_tx", "robot_ty", "robot_tz"):
                v[k] = repr(float(v[k]) * 1000)
        scaled.append(",".join(v))
    mixed = tmp_path / "mixed.csv"
    mixed.write_text("\n".join(scaled) + "\n")
    r2, s2 = handeye.read_stations(mixed, robot_units="mm")
    np.testing.assert_allclose(r2, robot, atol=1e-12)
    np.testing.assert_allclose(s2, sensor, atol=0)
    # An export's own names, as the command line's --column takes them.
    named = tmp_path / "named.csv"
    named.write_text(mixed.read_text().replace("robot_tx,robot_ty,robot_tz", "X,Y,Z", 1))
    r3, _ = handeye.read_stations(named, robot_units="mm", columns={"robot_tx": "X", "robot_ty": "Y", "robot_tz": "Z"})
    np.testing.assert_allclose(r3, r2, atol=0)
    with pytest.raises(ValueError, match="columns: 'robot_ty=X': the file's column is given to two of ours"):
        handeye.read_stations(named, columns={"robot_tx": "X", "robot_ty": "X"})

    # A folder of pictures with a UR export: as the command line pairs them.
    folder = data("recipes", "ur-pictures")
    args = dict(robot_format="ur", robot_units="mm", target="chessboard:9x6:0.025", calibrate_camera=True)
    got = handeye.solve(os.path.join(folder, "poses.txt"), images=os.path.join(folder, "pictures"), **args)
    code, out, err = run(cli, "solve", os.path.join(folder, "poses.txt"), "--images", os.path.join(folder, "pictures"),
                         "--robot-format", "ur", "--robot-units", "mm", "--target", "chessboard:9x6:0.025",
                         "--calibrate-camera", "--format", "json")
    assert code == 0, err
    np.testing.assert_allclose(got.X, np.array(json.loads(out)["transform"]["matrix"]), atol=1e-12)

    text = repr(by_model)
    assert text.startswith("<handeye.Result gripper_T_sensor translation [") and "roll-pitch-yaw [" in text, text
    t = by_model.X[:3, 3] * 1000
    assert f"[{t[0]:.3f}, {t[1]:.3f}, {t[2]:.3f}] mm" in text, text
    assert "eye-in-hand setup, method ml, " in text and "±[" in text, text


def test_the_type_stubs_name_every_keyword_the_functions_take():
    """The stubs that ship with the package drifted from the functions once (issue 20's `at`): each
    function's parameters, as the extension reports them, are the stub's."""
    import ast
    import inspect
    import pathlib

    stub = ast.parse((pathlib.Path(__file__).parent.parent / "handeye.pyi").read_text())
    checked = 0
    for node in stub.body:
        if isinstance(node, ast.FunctionDef) and hasattr(handeye, node.name):
            args = node.args
            stubbed = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
            actual = list(inspect.signature(getattr(handeye, node.name)).parameters)
            assert stubbed == actual, node.name
            checked += 1
    assert checked >= 10, checked
