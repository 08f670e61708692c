"""Forward kinematics from Python: the built-in arms and their URDFs against Paul's and Craig's DH
matrices multiplied out here in numpy, the joint recording solved as the command solves it, and the
mistakes refused or warned."""
import json
import warnings

import numpy as np
import pytest

import handeye
from conftest import data, run

UR5E = dict(d=[0.1625, 0, 0, 0.1333, 0.0997, 0.0996], a=[0, -0.425, -0.3922, 0, 0, 0],
            alpha=[np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0])
PANDA = dict(a=[0, 0, 0, 0.0825, -0.0825, 0, 0.088], d=[0.333, 0, 0.316, 0, 0.384, 0, 0],
             alpha=[0, -np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, np.pi / 2])


def paul(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def craig(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def ur5e(q):
    t = np.eye(4)
    for k in range(6):
        t = t @ paul(q[k], UR5E["d"][k], UR5E["a"][k], UR5E["alpha"][k])
    return t


def panda(q):
    t = np.eye(4)
    for k in range(7):
        t = t @ craig(q[k], PANDA["d"][k], PANDA["a"][k], PANDA["alpha"][k])
    return t @ craig(0, 0.107, 0, 0)


def test_built_in_models_match_the_textbook_matrices():
    rng = np.random.default_rng(3)
    q = rng.uniform(-3, 3, (50, 6))
    poses = handeye.forward_kinematics(q, robot_model="ur5e")
    assert poses.shape == (50, 4, 4)
    assert np.abs(poses - np.array([ur5e(r) for r in q])).max() < 1e-12
    q7 = rng.uniform(-1.5, 1.5, (50, 7))
    q7[:, 3] = rng.uniform(-3.0, -0.1, 50)  # joint 4's range is negative
    q7[:, 5] = rng.uniform(0.0, 3.7, 50)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        poses = handeye.forward_kinematics(q7, robot_model="panda")
    assert np.abs(poses - np.array([panda(r) for r in q7])).max() < 1e-12
    # One vector gives one 4×4; degrees are taken when declared.
    one = handeye.forward_kinematics(np.degrees(q[0]), robot_model="ur5e", angles="deg")
    assert one.shape == (4, 4) and np.abs(one - ur5e(q[0])).max() < 1e-12


def test_urdf_and_dh_table_files_agree_with_the_models():
    rng = np.random.default_rng(4)
    q = rng.uniform(-3, 3, (20, 6))
    model = handeye.Kinematics(robot_model="ur5e")
    assert model.joint_names[0] == "shoulder_pan_joint" and model.tip_frame == "tool0"
    urdf = handeye.Kinematics(data("kinematics", "ur5e.urdf"), base_link="base", tip_link="tool0")
    table = handeye.Kinematics(data("kinematics", "ur5e-dh.yaml"))
    for k in (urdf, table):
        assert np.abs(k.forward(q) - model.forward(q)).max() < 1e-12
    # A tool: the poses are the tool's.
    tool = np.eye(4)
    tool[:3, 3] = [0, 0, 0.2]
    tooled = handeye.forward_kinematics(q, robot_model="ur5e", tool=tool)
    assert np.abs(tooled - model.forward(q) @ tool).max() < 1e-12


def test_the_joint_recording_solves_as_the_command_solves_it(cli):
    path = data("kinematics", "ur5e-joints.csv")
    code, out, err = run(cli, "solve", path, "--robot-joints", "--robot-model", "ur5e", "--angles", "deg",
                         "--format", "json")
    assert code == 0, err
    result = handeye.solve(path, robot_joints=handeye.Kinematics(robot_model="ur5e"), angles="deg")
    assert result.to_dict() == json.loads(out)
    robot, sensor = handeye.read_stations(path, robot_joints=handeye.Kinematics(robot_model="ur5e"), angles="deg")
    # The robot poses read are the flange poses at the file's angles.
    joints = np.loadtxt(path, delimiter=",", skiprows=2)[:, :6]
    assert np.abs(robot - np.array([ur5e(np.radians(r)) for r in joints])).max() < 1e-12
    check = handeye.check(path, robot_joints=handeye.Kinematics(robot_model="ur5e"), angles="deg")
    assert check.verdict == "ok"


def test_check_names_the_wrong_dh_convention(cli, tmp_path):
    table = tmp_path / "modified.yaml"
    table.write_text(open(data("kinematics", "ur5e-dh.yaml")).read().replace("convention: standard",
                                                                              "convention: modified"))
    path = data("kinematics", "ur5e-joints.csv")
    code, out, err = run(cli, "check", path, "--robot-joints", "--kinematics", str(table), "--angles", "deg",
                         "--format", "json")
    assert code == 0, err
    check = handeye.check(path, robot_joints=handeye.Kinematics(table), angles="deg")
    assert check.to_dict() == json.loads(out)
    assert "dh-convention" in [f["kind"] for f in check.findings]


def test_joint_mistakes_are_refused_or_warned():
    with pytest.raises(handeye.InputError, match='angles="deg"'):
        handeye.forward_kinematics([[30, 60, 90, 120, 45, 10], [20, 50, 80, 100, 40, 10]], robot_model="ur5e")
    with pytest.raises(handeye.InputError, match="6 joints"):
        handeye.forward_kinematics([[0.1] * 5], robot_model="ur5e")
    with pytest.warns(UserWarning, match="station 1: joint panda_joint4"):
        handeye.forward_kinematics([0.0] * 7, robot_model="panda")
    with pytest.raises(handeye.InputError, match="not a built-in robot model"):
        handeye.Kinematics(robot_model="ur6")
    with pytest.raises(handeye.InputError, match="several leaf links"):
        handeye.Kinematics(data("kinematics", "ur5e.urdf"))
    with pytest.raises(ValueError, match="one of them"):
        handeye.Kinematics()
    with pytest.raises(handeye.InputError):
        handeye.solve(data("kinematics", "ur5e-joints.csv"), robot_joints=handeye.Kinematics(robot_model="ur5e"))


def test_inverse_kinematics_undoes_the_textbook_matrices():
    """Issue 22: joint values from poses. The poses are made here by Paul's and Craig's matrices;
    the solutions are put back through them, and the UR's are the joint values the poses came from."""
    rng = np.random.default_rng(5)
    q = rng.uniform(-3, 3, (40, 6))
    poses = np.array([ur5e(r) for r in q])
    for k in range(40):
        got = handeye.inverse_kinematics(poses[k], robot_model="ur5e", seed=q[k])
        assert np.abs(ur5e(got) - poses[k]).max() < 1e-9
        assert np.abs(np.angle(np.exp(1j * (got - q[k])))).max() < 1e-7
    # A stack, each solution nearest the one before, in degrees.
    many = handeye.Kinematics(robot_model="ur5e").inverse(poses[:5], angles="deg")
    assert many.shape == (5, 6)
    for k in range(5):
        assert np.abs(ur5e(np.radians(many[k])) - poses[k]).max() < 1e-9
    q7 = np.array([[0.3, -0.4, 0.2, -2.1, 0.1, 1.9, 0.7], [-0.8, 0.5, -0.3, -1.2, 0.6, 2.6, -1.1]])
    for r in q7:
        got = handeye.inverse_kinematics(panda(r), robot_model="panda")
        assert np.abs(panda(got) - panda(r)).max() < 1e-9
        lower = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
        upper = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
        assert np.all(got >= lower - 1e-9) and np.all(got <= upper + 1e-9)


def test_inverse_kinematics_mistakes_are_named():
    far = np.eye(4)
    far[:3, 3] = [3.0, 0.0, 0.5]
    with pytest.raises(handeye.InputError, match=r"poses\[1\]: the robot pose is out of reach"):
        handeye.inverse_kinematics(np.stack([ur5e(np.zeros(6)), far]), robot_model="ur5e")
    with pytest.raises(ValueError, match="seed"):
        handeye.inverse_kinematics(far, robot_model="ur5e", seed=[0.0, 0.0])
    with pytest.raises(ValueError, match="poses"):
        handeye.inverse_kinematics(np.eye(3), robot_model="ur5e")


def test_a_plan_is_reachable_and_shows_the_board(cli):
    """Issue 22 from Python: every planned station's joints give its pose by Paul's matrices, and
    the board, put where the plan says with OpenCV's projectPoints, lies wholly in the picture."""
    cv2 = pytest.importorskip("cv2")
    p = handeye.plan(robot_model="ur5e", stations=8)
    assert p["joints"].shape == (8, 6) and p["base_T_gripper"].shape == (8, 4, 4)
    x = np.array(p["x"]["matrix"])
    board = np.array(p["board_pose"]["matrix"])
    corners = np.array([[c * 0.025, r * 0.025, 0.0] for r in range(6) for c in range(9)])
    k = np.array([[610.0, 0, 320.0], [0, 610.0, 240.0], [0, 0, 1]])
    for q, t in zip(p["joints"], p["base_T_gripper"]):
        assert np.abs(ur5e(q) - t).max() < 1e-9
        obj = np.linalg.inv(t @ x) @ board
        px, _ = cv2.projectPoints(corners, cv2.Rodrigues(obj[:3, :3])[0], obj[:3, 3], k,
                                  np.array([-0.12, 0.03, 0, 0, 0]))
        px = px.reshape(-1, 2)
        assert px.min() >= 8 - 1e-6 and px[:, 0].max() <= 639 - 8 + 1e-6 and px[:, 1].max() <= 479 - 8 + 1e-6
    assert p["predicted"]["translation_mm"] < p["curve"][0]["translation_mm"]
    assert p["stations_csv"].splitlines()[0].endswith("wrist_2_joint,wrist_3_joint")
    assert p["urscript"].count("movej(") == 8
    # The same plan as the command's.
    code, stdout, err = run(cli, "plan", "--robot-model", "ur5e", "--stations", "8", "--format", "json")
    assert code == 0, err
    out = json.loads(stdout)
    assert np.allclose([s["joints"] for s in out["stations"]], p["joints"], atol=1e-12)


def test_plan_keywords_are_checked():
    with pytest.raises(ValueError, match="stations"):
        handeye.plan(robot_model="ur5e", stations=2)
    with pytest.raises(ValueError, match="keep_out"):
        handeye.plan(robot_model="ur5e", keep_out=[1, 2, 3])
    with pytest.raises(ValueError, match="max_tilt_deg"):
        handeye.plan(robot_model="ur5e", max_tilt_deg=120)
    with pytest.raises(ValueError, match="until_mm"):
        handeye.plan(robot_model="ur5e", stations=5, until_mm=0.3)
    with pytest.raises(ValueError, match="x"):
        handeye.plan(robot_model="ur5e", x=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="resolution"):
        handeye.plan(robot_model="ur5e", fov_deg=60)
    with pytest.raises(handeye.HandEyeError, match="candidate views are usable"):
        handeye.plan(robot_model="ur5e", min_square_px=900)
    p = handeye.plan(robot_model="panda", setup="eye-to-hand", stations=4)
    assert p["urscript"] is None and p["joints"].shape == (4, 7)
