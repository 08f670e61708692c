"""Issue 19: what Python took that it should have refused, or refused in the wrong words. Each test
names what was seen before it was fixed."""
import os
import subprocess
import sys

import numpy as np
import pytest

import handeye
from conftest import data


@pytest.fixture(scope="module")
def run():
    robot, sensor, _ = handeye.simulate(10, seed=2, rot_noise_deg=0.05, trans_noise_mm=0.2)
    return robot, sensor


def test_check_on_arrays_checks_the_numbers(run):
    """`check()` on arrays checked only their shapes: all-NaN translations and reflections gave "ok"."""
    robot, sensor = run
    nan = robot.copy()
    nan[:, :3, 3] = np.nan
    with pytest.raises(handeye.InputError, match=r"robot_poses\[0\] contains a non-finite number"):
        handeye.check(nan, sensor)
    reflected = sensor.copy()
    reflected[4, :3, :3] = -reflected[4, :3, :3]
    with pytest.raises(handeye.InputError, match=r"sensor_poses\[4\] is not a rotation matrix"):
        handeye.check(robot, reflected)
    scaled = robot.copy()
    scaled[2, :3, :3] *= 2
    with pytest.raises(handeye.InputError, match=r"robot_poses\[2\] is not a rotation matrix"):
        handeye.check(scaled, sensor)
    assert handeye.check(robot, sensor).verdict == "ok"


def test_refusals_quote_numbers_briefly(run):
    """`trans_noise_mm=1e300` was refused quoting 301 digits; a 1e300 translation was "inf m"."""
    robot, sensor = run
    with pytest.raises(ValueError) as e:
        handeye.solve(robot, sensor, trans_noise_mm=1e300)
    assert "'1e300' is out of range" in str(e.value) and len(str(e.value)) < 200
    far = robot.copy()
    far[3, 0, 3] = 1e300
    with pytest.raises(handeye.InputError, match=r"robot_poses\[3\]: the translation is 1\.000e300 m long"):
        handeye.solve(far, sensor)
    with pytest.raises(ValueError, match="rot_noise_deg: '1e9' is out of range"):
        handeye.simulate(5, rot_noise_deg=1e9)


def test_opencvs_arguments_are_named_for_what_is_in_them(run):
    """A NaN in `t_gripper2base[3]` was blamed on `R_gripper2base[3]`."""
    robot, sensor = run
    r, t = robot[:, :3, :3], robot[:, :3, 3:]
    t = t.copy()
    t[3, 1, 0] = np.nan
    with pytest.raises(handeye.InputError, match=r"t_gripper2base\[3\] contains a non-finite number"):
        handeye.calibrate_hand_eye(r, t, sensor[:, :3, :3], sensor[:, :3, 3:])


def test_complex_arrays_are_refused(run):
    """Complex arrays were cast to real with a warning, the imaginary parts dropped."""
    robot, sensor = run
    with pytest.raises(handeye.InputError, match="not an array of real numbers.*complex"):
        handeye.solve(robot.astype(complex), sensor)
    with pytest.raises(handeye.InputError, match=r"not an array of numbers \(its dtype is bool\)"):
        handeye.solve(robot.astype(bool), sensor)


def test_whole_numbers_too_large_are_named():
    """`simulate(2**70)` raised a bare "OverflowError: int too big to convert"."""
    with pytest.raises(ValueError, match=r"stations: '1180591620717411303424' is out of range"):
        handeye.simulate(2**70)
    with pytest.raises(ValueError, match=r"seed: '.*' is out of range: a seed is a whole number"):
        handeye.simulate(5, seed=2**80)
    with pytest.raises(ValueError, match=r"seed: '-1' is out of range"):
        handeye.simulate(5, seed=-1)
    with pytest.raises(ValueError, match=r"subpix_window: .* is out of range"):
        handeye.detect(data("opencv-stereo-chessboard", "stations.csv"), target="chessboard:9x6:0.025",
                       camera=data("opencv-stereo-chessboard", "right_intrinsics.yml"), subpix_window=2**70)


def test_a_path_as_bytes_is_a_path():
    """A bytes path was read as an array of robot poses ("sensor_poses is needed")."""
    path = data("moveit-eye-to-hand", "stations.csv")
    got = handeye.solve(os.fsencode(path), setup="eye-to-hand")
    want = handeye.solve(path, setup="eye-to-hand")
    assert np.array_equal(got.X, want.X)


def test_picture_options_without_pictures_are_refused():
    """`camera=` without `target=`, and `camera=` with `calibrate_camera=True`, were ignored."""
    path = data("moveit-eye-to-hand", "stations.csv")
    camera = data("opencv-stereo-chessboard", "right_intrinsics.yml")
    with pytest.raises(ValueError, match="camera applies to pictures .*: give target='SPEC' too"):
        handeye.solve(path, setup="eye-to-hand", camera=camera)
    with pytest.raises(ValueError, match="pixel_noise applies to pictures"):
        handeye.solve(path, setup="eye-to-hand", pixel_noise=0.2)
    with pytest.raises(ValueError, match="camera and calibrate_camera exclude each other"):
        handeye.solve(path, setup="eye-to-hand", camera=camera, calibrate_camera=True)


def test_a_tool_must_be_a_pose():
    """A NaN or 1e300 tool gave NaN poses."""
    q = np.radians([[10, -60, 80, -100, -90, 20]])
    for bad, says in [(np.nan, "non-finite"), (1e300, "beyond the 1000 km")]:
        tool = np.eye(4)
        tool[2, 3] = bad
        with pytest.raises(handeye.InputError, match=f"tool: .*{says}"):
            handeye.forward_kinematics(q, robot_model="ur5e", tool=tool)


def test_deeply_nested_xml_does_not_kill_the_interpreter(tmp_path):
    """A URDF of 100,000 nested elements killed the interpreter itself (SIGSEGV): run in a child, so
    that a crash is a failure here rather than the end of the test run."""
    urdf = tmp_path / "deep.urdf"
    urdf.write_text("<robot name='r'>\n" + "<a>" * 100_000 + "</a>" * 100_000 + "</robot>")
    camera = tmp_path / "deep.xml"
    camera.write_text("<a>" * 20_000 + "</a>" * 20_000)
    code = f"""
import handeye
for call in [lambda: handeye.forward_kinematics([[0.1]], kinematics={str(urdf)!r}),
             lambda: handeye.solve({data('opencv-stereo-chessboard', 'stations.csv')!r}, target='chessboard:9x6:0.025',
                                   camera={str(camera)!r})]:
    try:
        call()
    except handeye.InputError as e:
        assert 'nested more than 64 levels deep' in str(e), e
    else:
        raise SystemExit('accepted')
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
