"""handeye.calibrate_hand_eye and calibrate_robot_world_hand_eye against OpenCV, on the same data."""
import cv2
import numpy as np
import pytest

import handeye

OPENCV = {
    "tsai": cv2.CALIB_HAND_EYE_TSAI,
    "park": cv2.CALIB_HAND_EYE_PARK,
    "horaud": cv2.CALIB_HAND_EYE_HORAUD,
    "andreff": cv2.CALIB_HAND_EYE_ANDREFF,
    "daniilidis": cv2.CALIB_HAND_EYE_DANIILIDIS,
}


def split(poses):
    return [p[:3, :3] for p in poses], [p[:3, 3].reshape(3, 1) for p in poses]


def clean(n, seed=1, setup="eye-in-hand"):
    robot, sensor, truth = handeye.simulate(n, seed=seed, setup=setup)
    return robot, sensor, np.array(truth["transform"]["matrix"])


def homogeneous(r, t):
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = np.asarray(t).ravel()
    return m


@pytest.mark.parametrize("name", list(OPENCV))
def test_each_opencv_method_equals_opencv_where_opencv_is_right(name):
    """Clean data: every run where cv2 lands on the truth, ours equals cv2's to 1e-9; ours is exact in all."""
    agreed = 0
    for seed in range(1, 6):
        robot, sensor, truth = clean(10, seed)
        rg, tg = split(robot)
        rs, ts = split(sensor)
        r_cv, t_cv = cv2.calibrateHandEye(rg, tg, rs, ts, method=OPENCV[name])
        for method in (name, OPENCV[name]):
            r, t = handeye.calibrate_hand_eye(rg, tg, rs, ts, method=method)
            assert r.shape == (3, 3) and t.shape == (3, 1) and r.dtype == np.float64
            ours = homogeneous(r, t)
            assert np.abs(ours - truth).max() < 1e-9, (name, seed)
        cv = homogeneous(r_cv, t_cv)
        if np.abs(cv - truth).max() < 1e-6:
            assert np.abs(ours - cv).max() < 1e-9, (name, seed)
            agreed += 1
    assert agreed >= 3, f"{name}: cv2 right in only {agreed} of 5 runs"


def test_default_is_ml_and_exact_on_clean_data():
    robot, sensor, truth = clean(12, 4)
    r, t = handeye.calibrate_hand_eye(*split(robot), *split(sensor))
    assert np.abs(homogeneous(r, t) - truth).max() < 1e-9


def test_tsai_on_three_clean_stations():
    """Three stations: cv2's Tsai is off on some of these runs; ours is exact on all of them."""
    worst_cv = 0.0
    for seed in range(1, 21):
        robot, sensor, truth = clean(3, seed)
        rg, tg = split(robot)
        rs, ts = split(sensor)
        r, t = handeye.calibrate_hand_eye(rg, tg, rs, ts, method="tsai")
        assert np.abs(homogeneous(r, t) - truth).max() < 1e-9, seed
        r_cv, t_cv = cv2.calibrateHandEye(rg, tg, rs, ts, method=cv2.CALIB_HAND_EYE_TSAI)
        worst_cv = max(worst_cv, np.abs(homogeneous(r_cv, t_cv) - truth).max())
    assert worst_cv > 1e-3, f"cv2's Tsai was exact on every 3-station run ({worst_cv})"


def test_every_input_form_opencv_takes():
    robot, sensor, truth = clean(8, 2)
    rg = robot[:, :3, :3]
    tg = robot[:, :3, 3]
    rs = sensor[:, :3, :3]
    ts = sensor[:, :3, 3]
    rvec = lambda rs_: np.array([cv2.Rodrigues(r)[0] for r in rs_])  # (N, 3, 1)
    forms = {
        "lists of 3x3 and 3x1": ([*rg], [t.reshape(3, 1) for t in tg], [*rs], [t.reshape(3, 1) for t in ts]),
        "tuples": (tuple(rg), tuple(tg), tuple(rs), tuple(ts)),
        "(N,3,3) and (N,3)": (rg, tg, rs, ts),
        "(N,3,1) rotation vectors": (rvec(rg), tg[:, :, None], rvec(rs), ts[:, :, None]),
        "(N,1,3) rotation vectors": (rvec(rg).transpose(0, 2, 1), tg[:, None, :], rvec(rs).transpose(0, 2, 1), ts[:, None, :]),
        "(N,3) rotation vectors": (rvec(rg)[:, :, 0], tg, rvec(rs)[:, :, 0], ts),
        "lists of 1x3 rotation vectors": ([v.T for v in rvec(rg)], [*tg], [v.T for v in rvec(rs)], [*ts]),
        "float32": (rg.astype(np.float32), tg.astype(np.float32), rs.astype(np.float32), ts.astype(np.float32)),
    }
    for label, args in forms.items():
        r, t = handeye.calibrate_hand_eye(*args, method="park")
        tol = 1e-4 if label == "float32" else 1e-9
        assert np.abs(homogeneous(r, t) - truth).max() < tol, label
        # And OpenCV takes the same objects.
        cv2.calibrateHandEye(*args, method=cv2.CALIB_HAND_EYE_PARK)


def test_list_items_are_read_by_their_own_layout():
    """Lists of float64 arrays are read in place, by each item's strides; anything unusual falls back to numpy."""
    robot, sensor, truth = clean(8, 3)
    rg, tg, rs, ts = robot[:, :3, :3], robot[:, :3, 3], sensor[:, :3, :3], sensor[:, :3, 3]

    def reversed_rows(m):
        flipped = np.ascontiguousarray(m[::-1])
        view = flipped[::-1]
        assert view.strides[0] < 0
        return view

    forms = {
        "Fortran-ordered items": ([np.asfortranarray(r) for r in rg], [*tg], [np.asfortranarray(r) for r in rs], [*ts]),
        "items with negative strides": ([reversed_rows(r) for r in rg], [*tg], [reversed_rows(r) for r in rs], [*ts]),
        "big-endian items": ([r.astype(">f8") for r in rg], [*tg], [r.astype(">f8") for r in rs], [*ts]),
        "float32 and float64 mixed": ([r.astype(np.float32) if i % 2 else r for i, r in enumerate(rg)], [*tg], [*rs], [*ts]),
        "nested Python lists": ([r.tolist() for r in rg], [t.tolist() for t in tg], [r.tolist() for r in rs], [*ts]),
    }
    for label, args in forms.items():
        r, t = handeye.calibrate_hand_eye(*args, method="park")
        tol = 1e-6 if label == "float32 and float64 mixed" else 1e-9
        assert np.abs(homogeneous(r, t) - truth).max() < tol, label
    with pytest.raises(handeye.HandEyeError, match="not an array of numbers"):
        handeye.calibrate_hand_eye([rg[0], tg[0][:, None]] + [*rg[2:]], [*tg], [*rs], [*ts])


def test_eye_to_hand_as_opencv_documents_it():
    """cv2's eye-to-hand recipe (base2gripper in place of gripper2base) gives cam2base, as solve does."""
    robot, sensor, truth = clean(10, 3, setup="eye-to-hand")
    inverted = np.array([np.linalg.inv(p) for p in robot])
    r, t = handeye.calibrate_hand_eye(*split(inverted), *split(sensor))
    assert np.abs(homogeneous(r, t) - truth).max() < 1e-9
    assert np.abs(handeye.solve(robot, sensor, setup="eye-to-hand").X - truth).max() < 1e-9


@pytest.mark.parametrize("name,flag", [("shah", cv2.CALIB_ROBOT_WORLD_HAND_EYE_SHAH), ("li", cv2.CALIB_ROBOT_WORLD_HAND_EYE_LI)])
def test_robot_world_equals_opencv(name, flag):
    robot, sensor, truth = clean(10, 5)
    _, _, target = None, None, None
    base2gripper = np.array([np.linalg.inv(p) for p in robot])
    rw, tw = split(sensor)
    rb, tb = split(base2gripper)
    cv = cv2.calibrateRobotWorldHandEye(rw, tw, rb, tb, method=flag)
    for method in (name, flag):
        ours = handeye.calibrate_robot_world_hand_eye(rw, tw, rb, tb, method=method)
        assert len(ours) == 4 and [a.shape for a in ours] == [(3, 3), (3, 1), (3, 3), (3, 1)]
        for a, b in zip(ours, cv):
            assert np.abs(a - b).max() < 1e-9, (name, method)
    # gripper2cam is X⁻¹.
    assert np.abs(homogeneous(ours[2], ours[3]) @ truth - np.eye(4)).max() < 1e-9


def test_where_opencv_answers_silently_we_refuse():
    """Rotations about one axis only: X's translation along it is not determined. cv2 returns a
    matrix; we raise, naming what is free."""
    robot, sensor, _ = clean(6, 1)
    axis = np.array([0.0, 0.0, 1.0])
    x = np.eye(4)
    x[:3, 3] = [0.01, 0.02, 0.03]
    robot = np.array([homogeneous(cv2.Rodrigues(axis * a)[0], [0.1 * a, 0, 0]) for a in (0.1, 0.5, 0.9, 1.4)])
    target = homogeneous(np.eye(3), [0.5, 0, 0.3])
    sensor = np.array([np.linalg.inv(x) @ np.linalg.inv(r) @ target for r in robot])
    r_cv, _ = cv2.calibrateHandEye(*split(robot), *split(sensor))
    assert r_cv.shape == (3, 3)
    with pytest.raises(handeye.DegenerateMotionError, match="translation along k is not"):
        handeye.calibrate_hand_eye(*split(robot), *split(sensor))
    with pytest.raises(ValueError):
        handeye.calibrate_hand_eye(*split(robot), *split(sensor), method="tsai")


def test_bad_arguments_raise():
    robot, sensor, _ = clean(6, 1)
    rg, tg = split(robot)
    rs, ts = split(sensor)
    with pytest.raises(handeye.InputError, match="R_gripper2base: expected N rotation matrices"):
        handeye.calibrate_hand_eye(np.zeros((6, 2, 2)), tg, rs, ts)
    with pytest.raises(handeye.InputError, match="has 6 rotations and t_target2cam 5 translations"):
        handeye.calibrate_hand_eye(rg, tg, rs, ts[:5])
    bent = [r.copy() for r in rg]
    bent[2] = bent[2] * 1.1
    with pytest.raises(handeye.InputError, match=r"R_gripper2base\[2\] is not a rotation matrix"):
        handeye.calibrate_hand_eye(bent, tg, rs, ts)
    nan = [t.copy() for t in ts]
    nan[4][1] = np.nan
    with pytest.raises(handeye.InputError, match=r"t_target2cam\[4\] contains a non-finite number"):
        handeye.calibrate_hand_eye(rg, tg, rs, nan)
    with pytest.raises(ValueError, match="unknown method|no method|'nope'"):
        handeye.calibrate_hand_eye(rg, tg, rs, ts, method="nope")
    with pytest.raises(ValueError, match="constants run from 0 to 4"):
        handeye.calibrate_hand_eye(rg, tg, rs, ts, method=7)
    with pytest.raises(handeye.InputError, match="not an array of numbers"):
        handeye.calibrate_hand_eye([["a"]], tg, rs, ts)
