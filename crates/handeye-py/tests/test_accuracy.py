"""What an answer means in millimetres, from Python: `Result.cross_validation` against a leave-one-out
computed here from `handeye.solve` and numpy, `Result.predict` against the first-order propagation
written here in numpy, and `handeye.compare`."""
import json

import numpy as np
import pytest

import handeye

from conftest import data, run


def angle_deg(r):
    return np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1)))


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@pytest.mark.parametrize("setup", ["eye-in-hand", "eye-to-hand"])
def test_cross_validation_equals_an_independent_leave_one_out(setup):
    robot, sensor, _ = handeye.simulate(12, seed=4, setup=setup, rot_noise_deg=0.1, trans_noise_mm=0.5,
                                        robot_rot_noise_deg=0.05, robot_trans_noise_mm=0.3)
    cv = handeye.solve(robot, sensor, setup=setup).cross_validation
    assert cv["scheme"] == "leave-one-out" and cv["folds"] == 12
    errors = []
    for i in range(12):
        keep = [k for k in range(12) if k != i]
        r = handeye.solve(robot[keep], sensor[keep], setup=setup)
        x, z = r.X, r.target
        # OBJ = X⁻¹ · T6⁻¹ · Z, with T6 = base_T_gripper eye-in-hand and its inverse eye-to-hand.
        t6_inverse = np.linalg.inv(robot[i]) if setup == "eye-in-hand" else robot[i]
        predicted = np.linalg.inv(x) @ t6_inverse @ z
        mm = np.linalg.norm(predicted[:3, 3] - sensor[i][:3, 3]) * 1e3
        deg = angle_deg(predicted[:3, :3].T @ sensor[i][:3, :3])
        got = cv["stations"][i]
        assert got["station"] == i + 1
        assert abs(got["translation_mm"] - mm) < 1e-6, (i, got, mm)
        assert abs(got["rotation_deg"] - deg) < 1e-6, (i, got, deg)
        errors.append(mm)
    assert abs(cv["rms_translation_mm"] - np.sqrt(np.mean(np.square(errors)))) < 1e-6
    # Where each station puts the constant transform, from the answer on every station.
    full = handeye.solve(robot, sensor, setup=setup)
    t6 = robot if setup == "eye-in-hand" else np.linalg.inv(robot)
    implied = t6 @ full.X @ sensor
    offsets = (implied[:, :3, 3] - full.target[:3, 3]) * 1e3
    assert np.abs(np.array([s["offset_mm"] for s in cv["spread"]]) - offsets).max() < 1e-9


def test_a_prediction_is_the_first_order_propagation():
    robot, sensor, _ = handeye.simulate(15, seed=2, rot_noise_deg=0.05, trans_noise_mm=0.3,
                                        robot_rot_noise_deg=0.1, robot_trans_noise_mm=0.5)
    r = handeye.solve(robot, sensor)
    p = np.array([0.02, -0.01, 0.55])
    got = r.predict(p, base_T_gripper=robot[3])["points"][0]
    x, t6 = r.X, robot[3]
    assert np.allclose(got["base_point"], (t6 @ x @ np.append(p, 1))[:3], atol=1e-12)
    # X's error, the robot's reading and the sensor's own, each pushed through q = T6 · X · p.
    cov_x = np.array(r.uncertainty["covariance"])
    j = t6[:3, :3] @ np.hstack([-skew(x[:3, :3] @ p), np.eye(3)])
    noise = r.noise
    rr, rt = np.radians(noise["robot_rot_deg"]), noise["robot_trans_mm"] * 1e-3
    st = noise["sensor_trans_mm"] * 1e-3
    v = skew(t6[:3, :3] @ (x @ np.append(p, 1))[:3])
    want = j @ cov_x @ j.T + rr ** 2 * v @ v.T + (rt ** 2 + st ** 2) * np.eye(3)
    assert np.allclose(np.array(got["covariance_mm2"]) * 1e-6, want, rtol=1e-9, atol=1e-15)
    assert got["largest_sigma_mm"] == pytest.approx(np.sqrt(np.linalg.eigvalsh(want).max()) * 1e3, rel=1e-9)
    assert got["dominant"] in ("x-rotation", "x-translation", "robot", "sensor")
    # Several points at once, and the points given to solve.
    assert len(r.predict([[0, 0, 0.5], [0.1, 0, 0.5]])["points"]) == 2
    at = handeye.solve(robot, sensor, at=[[0, 0, 0.5]]).prediction
    assert at["points_from"] == "given" and at["points"][0]["sensor_point"] == [0, 0, 0.5]
    assert handeye.solve(robot, sensor).prediction["points_from"] == "board"


def test_predictions_and_cross_validation_equal_the_commands(cli, tmp_path):
    path = data("moveit-eye-to-hand/stations.csv")
    code, out, err = run(cli, "solve", path, "--setup", "eye-to-hand", "--format", "json", "--at", "0 0 0.8")
    assert code == 0, err
    want = json.loads(out)
    got = handeye.solve(path, setup="eye-to-hand", at=[0, 0, 0.8])
    assert got.prediction == want["prediction"]
    assert got.cross_validation == want["cross_validation"]


def test_bad_points_and_methods_without_a_covariance_are_refused():
    robot, sensor, _ = handeye.simulate(10, seed=1, rot_noise_deg=0.1, trans_noise_mm=0.5)
    r = handeye.solve(robot, sensor)
    for bad, words in [([0, 0], "points"), ([0, np.nan, 1], "not finite"), ([0, 0, 1e9], "1000 m"),
                       ("0 0 1", "points")]:
        with pytest.raises((ValueError, TypeError), match=words):
            r.predict(bad)
    with pytest.raises(ValueError, match="ml"):
        handeye.solve(robot, sensor, method="tsai").predict([0, 0, 0.5])
    with pytest.raises(ValueError, match="ml"):
        handeye.solve(robot, sensor, method="tsai", at=[0, 0, 0.5])
    with pytest.raises(ValueError, match="base_T_gripper"):
        r.predict([0, 0, 0.5], base_T_gripper=np.eye(3))
    assert handeye.solve(robot, sensor, method="tsai").prediction is None


def test_compare_says_same_and_moved(tmp_path):
    robot, sensor, _ = handeye.simulate(15, seed=3, rot_noise_deg=0.05, trans_noise_mm=0.3)
    a = handeye.solve(robot, sensor)
    same = handeye.compare(a, a)
    assert same["verdict"] == "same" and same["worst_sigmas"] == 0
    # The same answer through its JSON file, and one whose X moved by 10 mm.
    path = tmp_path / "a.json"
    path.write_text(a.to_json())
    assert handeye.compare(a, str(path))["verdict"] == "same"
    moved = json.loads(a.to_json())
    moved["transform"]["matrix"][0][3] += 0.01
    (tmp_path / "b.json").write_text(json.dumps(moved))
    got = handeye.compare(path, tmp_path / "b.json", max_sigma=3)
    assert got["verdict"] == "moved" and got["worst_sigmas"] > 3
    assert got["points"][0]["distance_mm"] == pytest.approx(10.0, abs=0.1)
    # Errors name what is wrong.
    with pytest.raises(ValueError, match="no uncertainty"):
        handeye.compare(a, handeye.solve(robot, sensor, method="tsai"))
    (tmp_path / "bad.json").write_text('{"setup": "eye-in-hand",\n "method": 3}')
    with pytest.raises(handeye.InputError) as e:
        handeye.compare(a, tmp_path / "bad.json")
    assert e.value.line == 2 and e.value.file.endswith("bad.json")
    with pytest.raises(ValueError, match="max_sigma"):
        handeye.compare(a, a, max_sigma=-1)
    with pytest.raises(ValueError, match="Result"):
        handeye.compare(a, 5)
