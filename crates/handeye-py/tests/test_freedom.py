"""Robots that cannot turn every way, from Python: a SCARA's run refused without a known height and
solved with one, the held fit against an independent maximum-likelihood fit written here with scipy
(the same model, the same value held), a gantry's with a known position, and bad keywords."""
import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import handeye


def scara(setup, seed=3, **noise):
    return handeye.simulate(15, setup=setup, seed=seed, robot="scara", tilt_deg=0.05, **noise)


def truth_height(truth, setup):
    """The target's height in the base frame eye-in-hand; the camera's eye-to-hand (both base z)."""
    key = "target" if setup == "eye-in-hand" else "transform"
    return np.array(truth[key]["matrix"])[2, 3]


@pytest.mark.parametrize("setup", ["eye-in-hand", "eye-to-hand"])
def test_a_scara_is_refused_without_its_height_and_exact_with_it(setup):
    robot, sensor, truth = scara(setup)
    with pytest.raises(handeye.DegenerateMotionError, match="target_height= or sensor_offset="):
        handeye.solve(robot, sensor, setup=setup)
    known = {"target_height" if setup == "eye-in-hand" else "sensor_offset": truth_height(truth, setup)}
    r = handeye.solve(robot, sensor, setup=setup, **known)
    assert r.motion_class["class"] == "parallel-rotation-axes"
    assert r.motion_class["axis_base"][2] > 0.9999
    (held,) = r.constraints
    assert held["quantity"] == next(iter(known)) and held["source"] == "user" and held["used"]
    np.testing.assert_allclose(r.X, np.array(truth["transform"]["matrix"]), atol=1e-9)
    free = handeye.solve(robot, sensor, setup=setup, allow_undetermined=True)
    assert free.constraints[0]["source"] == "free" and free.constraints[0]["value_m"] == 0.0


def log_rotation(r):
    return Rotation.from_matrix(r).as_rotvec()


def pose(v):
    t = np.eye(4)
    t[:3, :3] = Rotation.from_rotvec(v[:3]).as_matrix()
    t[:3, 3] = v[3:]
    return t


def scipy_fit(robot, sensor, setup, height, sigma_rot, sigma_trans, start_x, start_z):
    """Maximum likelihood of X and the second constant over the stations' sensor poses,
    OBJ = X⁻¹ A Z (A = base_T_gripper⁻¹ eye-in-hand, base_T_gripper eye-to-hand), the residual
    (log(R_OBJ R_pred^T) / σ_r, (t_OBJ − t_pred) / σ_t), with the free coordinate held exactly: the
    target's z in the base frame eye-in-hand, the camera's z eye-to-hand."""
    a = [np.linalg.inv(t) if setup == "eye-in-hand" else t for t in robot]

    def unpack(p):
        x, z = pose(p[:6]), pose(p[6:12])
        if setup == "eye-in-hand":
            z[2, 3] = height
        else:
            x[2, 3] = height
        return x, z

    def residuals(p):
        x, z = unpack(p)
        out = []
        for ai, m in zip(a, sensor):
            pred = np.linalg.inv(x) @ ai @ z
            out.extend(log_rotation(m[:3, :3] @ pred[:3, :3].T) / sigma_rot)
            out.extend((m[:3, 3] - pred[:3, 3]) / sigma_trans)
        return np.array(out)

    p0 = np.concatenate([log_rotation(start_x[:3, :3]), start_x[:3, 3], log_rotation(start_z[:3, :3]), start_z[:3, 3]])
    fit = least_squares(residuals, p0, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
    return unpack(fit.x)


@pytest.mark.parametrize("setup", ["eye-in-hand", "eye-to-hand"])
def test_the_held_fit_is_the_maximum_likelihood_an_independent_fit_finds(setup):
    rot, trans = 0.05, 0.3
    robot, sensor, truth = scara(setup, seed=8, rot_noise_deg=rot, trans_noise_mm=trans)
    h = truth_height(truth, setup)
    known = {"target_height" if setup == "eye-in-hand" else "sensor_offset": h}
    r = handeye.solve(robot, sensor, setup=setup, rot_noise_deg=rot, trans_noise_mm=trans,
                      robot_rot_noise_deg=0, robot_trans_noise_mm=0, **known)
    # Started away from handeye's answer (2 mm, 0.3°), so that the two fits meet only at the optimum.
    nudge = pose(np.array([0.003, -0.004, 0.002, 0.002, -0.001, 0.0]))
    x, z = scipy_fit(robot, sensor, setup, h, np.radians(rot), trans * 1e-3, r.X @ nudge, r.target)
    np.testing.assert_allclose(r.X[:3, 3], x[:3, 3], atol=2e-7)
    assert np.degrees(np.linalg.norm(log_rotation(r.X[:3, :3].T @ x[:3, :3]))) < 2e-5
    # Its σ along what was held is nothing of its own: the target's (eye-in-hand) or X's along z.
    assert r.constraints[0]["sigma_mm"] is None


@pytest.mark.parametrize("setup", ["eye-in-hand", "eye-to-hand"])
def test_a_gantry_is_solved_with_a_known_position(setup):
    robot, sensor, truth = handeye.simulate(12, setup=setup, seed=2, robot="gantry")
    with pytest.raises(handeye.DegenerateMotionError, match="target_position="):
        handeye.solve(robot, sensor, setup=setup)
    position = np.array(truth["target"]["matrix"])[:3, 3]
    r = handeye.solve(robot, sensor, setup=setup, target_position=list(position))
    assert r.motion_class["class"] == "translation-only" and len(r.constraints) == 3
    np.testing.assert_allclose(r.X, np.array(truth["transform"]["matrix"]), atol=1e-9)


def test_bad_known_values_are_refused_by_keyword():
    robot, sensor, _ = scara("eye-in-hand")
    for kwargs, name in [
        ({"target_height": float("nan")}, "target_height"),
        ({"target_height": 1e6}, "target_height"),
        ({"target_height": 0.1, "sensor_offset": 0.1}, "target_height and sensor_offset"),
        ({"known_sigma_mm": 1.0}, "known_sigma_mm"),
        ({"target_height": 0.1, "known_sigma_mm": -1.0}, "known_sigma_mm"),
    ]:
        with pytest.raises(ValueError, match=name):
            handeye.solve(robot, sensor, **kwargs)
    with pytest.raises(ValueError, match="target_position"):
        handeye.solve(robot, sensor, target_position=[1.0, 2.0])
    with pytest.raises(ValueError, match="robot="):
        handeye.simulate(5, robot="delta")
    with pytest.raises(ValueError, match="tilt_deg"):
        handeye.simulate(5, robot="scara", tilt_deg=45)
