"""The command line and Python refuse the same requests alike: both go through one request layer
(`crates/handeye-request`), so each option's range, default and error class is written once. Each
case is fed to both; the refusal must come from the same rule (the same words after the option's
name) and of the same class (exit 2 and ValueError; exit 3 and DegenerateMotionError)."""
import pytest

import handeye
from conftest import data, run

MOVEIT = data("moveit-eye-to-hand", "stations.csv")

# (the command line's option, Python's keyword, a refused value, the range's words)
OUT_OF_RANGE = [
    ("--rot-noise-deg", "rot_noise_deg", "46", "a rotation noise σ is above 0 and at most 45 degrees"),
    ("--rot-noise-deg", "rot_noise_deg", "-1", "a rotation noise σ is above 0 and at most 45 degrees"),
    ("--rot-noise-deg", "rot_noise_deg", "0", "a rotation noise σ is above 0 and at most 45 degrees"),
    ("--trans-noise-mm", "trans_noise_mm", "1000.5", "a translation noise σ is above 0 and at most 1000 mm"),
    ("--robot-rot-noise-deg", "robot_rot_noise_deg", "90", "a rotation noise σ is from 0 to 45 degrees"),
    ("--robot-trans-noise-mm", "robot_trans_noise_mm", "-0.5", "a translation noise σ is from 0 to 1000 mm"),
    ("--min-rotation-deg", "min_rotation_deg", "400", "a motion's rotation is from 0 to below 180 degrees"),
    ("--min-rotation-deg", "min_rotation_deg", "180", "a motion's rotation is from 0 to below 180 degrees"),
    ("--max-rot-sigma-deg", "max_rot_sigma_deg", "0", "a rotation σ limit is above 0 and at most 45 degrees"),
    ("--max-trans-sigma-mm", "max_trans_sigma_mm", "2000", "a translation σ limit is above 0 and at most 1000 mm"),
]


@pytest.mark.parametrize("flag,keyword,value,words", OUT_OF_RANGE)
def test_out_of_range_values_are_refused_alike(cli, flag, keyword, value, words):
    code, out, err = run(cli, "solve", MOVEIT, "--setup", "eye-to-hand", flag, value)
    assert code == 2 and out == "", err
    assert words in err, err
    with pytest.raises(ValueError) as python:
        handeye.solve(MOVEIT, setup="eye-to-hand", **{keyword: float(value)})
    assert not isinstance(python.value, handeye.DegenerateMotionError)
    # The same rule's words, after Python's own name of the option.
    assert str(python.value).startswith(f"{keyword}: ")
    assert words in str(python.value)


def test_python_took_noise_the_command_refuses():
    """Before the request layer, Python took 46° and 2000 mm of noise that the command refused."""
    for keyword, value in [("rot_noise_deg", 46.0), ("trans_noise_mm", 2000.0), ("robot_rot_noise_deg", 50.0)]:
        with pytest.raises(ValueError, match="out of range"):
            handeye.solve(MOVEIT, setup="eye-to-hand", **{keyword: value})


def test_the_ends_of_the_ranges_are_taken_alike(cli):
    for flag, keyword, value in [("--rot-noise-deg", "rot_noise_deg", "45"),
                                 ("--robot-rot-noise-deg", "robot_rot_noise_deg", "0"),
                                 ("--min-rotation-deg", "min_rotation_deg", "0")]:
        code, _, err = run(cli, "solve", MOVEIT, "--setup", "eye-to-hand", "--allow-undetermined", flag, value)
        assert code == 0, err
        handeye.solve(MOVEIT, setup="eye-to-hand", allow_undetermined=True, **{keyword: float(value)})


@pytest.mark.parametrize("flag,keyword,value,words", [
    ("--units", "units", "cm", "m"),
    ("--angles", "angles", "grad", "rad"),
])
def test_unit_words_are_refused_alike(cli, flag, keyword, value, words):
    code, _, err = run(cli, "solve", MOVEIT, flag, value)
    assert code == 2 and f"'{value}'" in err, err
    with pytest.raises(ValueError, match=f"{keyword}: '{value}' is not a unit of"):
        handeye.read_stations(MOVEIT, **{keyword: value})


def test_pictures_without_a_camera_are_refused_alike(cli):
    rig = data("opencv-stereo-chessboard", "stations.csv")
    code, _, err = run(cli, "solve", rig, "--target", "chessboard:9x6:0.025")
    assert code == 2 and "needs the camera" in err and "--camera FILE" in err, err
    with pytest.raises(ValueError, match="target needs the camera: camera='FILE', or calibrate_camera=True to estimate it"):
        handeye.solve(rig, target="chessboard:9x6:0.025")
    assert "--target needs the camera: --camera FILE, or --calibrate-camera to estimate it" in err


def test_a_window_out_of_range_is_refused_alike(cli):
    rig = data("opencv-stereo-chessboard", "stations.csv")
    camera = data("opencv-stereo-chessboard", "right_intrinsics.yml")
    code, _, err = run(cli, "solve", rig, "--target", "chessboard:9x6:0.025", "--camera", camera,
                       "--subpix-window", "0")
    words = "a window's half-size is a whole number from 1 to 100 pixels"
    assert code == 2 and words in err, err
    with pytest.raises(ValueError, match=f"subpix_window: '0' is out of range: {words}"):
        handeye.solve(rig, target="chessboard:9x6:0.025", camera=camera, subpix_window=0)


def test_too_few_stations_are_undetermined_in_both(cli, tmp_path):
    """Python raised DegenerateMotionError for two stations given as arrays and InputError for a file
    of two; the command exited 1. All three now say the motions do not determine X."""
    few = tmp_path / "few.csv"
    lines = [line for line in open(MOVEIT).read().splitlines() if not line.startswith("#")]
    few.write_text("\n".join(lines[:3]) + "\n")
    code, out, err = run(cli, "solve", str(few), "--setup", "eye-to-hand")
    assert code == 3 and out == "" and ":3: only 2 stations; at least 3 are needed" in err, err
    with pytest.raises(handeye.DegenerateMotionError, match=":3: only 2 stations; at least 3 are needed"):
        handeye.solve(str(few), setup="eye-to-hand")
    robot, sensor, _ = handeye.simulate(2, seed=1)
    with pytest.raises(handeye.DegenerateMotionError, match="at least 3 are needed"):
        handeye.solve(robot, sensor)


def test_an_unknown_robot_model_is_refused_alike(cli):
    """One list of built-in models, one refusal (it was written in io and again in the command)."""
    words = "'ur6' is not a built-in robot model: use ur3e, ur5e, ur10e, ur16e, panda"
    code, out, err = run(cli, "fk", data("kinematics", "ur5e-joints.csv"), "--robot-model", "ur6")
    assert code == 2 and out == "" and words in err, err
    with pytest.raises(handeye.InputError) as python:
        handeye.Kinematics(robot_model="ur6")
    assert str(python.value).startswith("robot_model: ")
    assert words in str(python.value)
    for model in ["ur3e", "ur5e", "ur10e", "ur16e", "panda"]:
        assert handeye.Kinematics(robot_model=model).joint_names
