#!/usr/bin/env python3
"""The default method (ml) against an independent maximum-likelihood reference (scipy least_squares).

On simulated runs (`handeye simulate`) the reference minimises the same likelihood as handeye's `ml`:
station i predicts the sensor pose P_i = W A_i Z (W = X^-1, A_i = T6_i^-1, Z the second constant) and
the residual is (log(R_meas R_pred^T) / sigma_r, (t_meas - t_pred) / sigma_t), with the true sigma. It
is written here from that definition (scipy's numeric Jacobian, rotation vectors as parameters,
started from OpenCV's Park), sharing no code with handeye.

Rows: 10, 20, 50 stations, both setups, sensor noise 0.1 deg / 1 mm. Then 20 % and 55 % corrupted
stations (handeye --outliers 0.2 and 0.55: off by up to 20 deg and 50 mm), where handeye sees all
stations and the reference only the good ones. Then the share of true errors within +-2 sigma of handeye's reported
uncertainty. Needs numpy, scipy, opencv-python-headless. Exits non-zero if a target is missed:
ratio <= 1.03 (clean), <= 1.2 (corrupted), coverage within 0.93..0.97.
Usage: python3 bench/compare_scipy.py [--seeds 100]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

sys.path.insert(0, os.path.dirname(__file__))
from compare_opencv import error, opencv_solutions, read_stations  # noqa: E402


def reference(stations, setup, sr, st, x0):
    """ML estimate of X from the given stations (each (base_T_gripper, sensor_T_target))."""
    a = [np.linalg.inv(p[0]) if setup == "eye-in-hand" else p[0] for p in stations]
    meas = [p[1] for p in stations]
    w0 = np.linalg.inv(x0)
    z0 = np.mean([np.linalg.inv(ai) @ np.linalg.inv(w0) @ mi for ai, mi in zip(a, meas)], axis=0)
    u, _, vt = np.linalg.svd(z0[:3, :3])
    z0[:3, :3] = u @ np.diag([1, 1, np.linalg.det(u @ vt)]) @ vt

    def unpack(p):
        w = np.eye(4)
        w[:3, :3] = Rotation.from_rotvec(p[0:3]).as_matrix()
        w[:3, 3] = p[3:6]
        z = np.eye(4)
        z[:3, :3] = Rotation.from_rotvec(p[6:9]).as_matrix()
        z[:3, 3] = p[9:12]
        return w, z

    def residuals(p):
        w, z = unpack(p)
        out = []
        for ai, mi in zip(a, meas):
            pred = w @ ai @ z
            out.extend(Rotation.from_matrix(mi[:3, :3] @ pred[:3, :3].T).as_rotvec() / sr)
            out.extend((mi[:3, 3] - pred[:3, 3]) / st)
        return np.array(out)

    p0 = np.concatenate([Rotation.from_matrix(w0[:3, :3]).as_rotvec(), w0[:3, 3],
                         Rotation.from_matrix(z0[:3, :3]).as_rotvec(), z0[:3, 3]])
    sol = least_squares(residuals, p0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    w, _ = unpack(sol.x)
    return np.linalg.inv(w)


def park(stations, setup):
    x = opencv_solutions(stations, setup)["park"]
    if x is None:
        raise RuntimeError("OpenCV's Park failed; the reference needs a starting point")
    return x


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "handeye"))
    args = ap.parse_args()
    tmp = tempfile.mkdtemp()
    csv, truth = os.path.join(tmp, "s.csv"), os.path.join(tmp, "t.json")
    sr, st = math.radians(0.1), 1e-3
    ok = True
    print(f"{args.seeds} seeds per row; sensor noise 0.1 deg / 1 mm; RMS over seeds of the error of X.\n")
    print("| setup | stations | outliers | handeye ml rot [deg] | reference rot [deg] | ratio | handeye ml trans [mm] | reference trans [mm] | ratio | within 2σ |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for setup in ("eye-in-hand", "eye-to-hand"):
        for n, frac in ((10, 0.0), (20, 0.0), (50, 0.0), (20, 0.2), (20, 0.55)):
            acc = np.zeros(4)
            inside = total = refused = 0
            for seed in range(args.seeds):
                subprocess.run([args.binary, "simulate", "--stations", str(n), "--setup", setup, "--seed", str(seed),
                                "--rot-noise-deg", "0.1", "--trans-noise-mm", "1", "--outliers", str(frac),
                                "--out", csv, "--truth", truth, "--force"], check=True)
                t = json.load(open(truth))
                x_true = np.array(t["transform"]["matrix"])
                solved = subprocess.run([args.binary, "solve", csv, "--setup", setup, "--format", "json"],
                                        capture_output=True)
                if solved.returncode == 3:
                    # Refused as undetermined (1σ beyond 2° or 25 mm): no answer to score.
                    refused += 1
                    continue
                solved.check_returncode()
                ours = json.loads(solved.stdout)
                x = np.array(ours["transform"]["matrix"])
                stations = read_stations(csv)
                bad = {i - 1 for i in t["outliers"]}
                good = [s for i, s in enumerate(stations) if i not in bad]
                x_ref = reference(good, setup, sr, st, park(good, setup))
                r1, t1 = error(x, x_true)
                r2, t2 = error(x_ref, x_true)
                acc += [r1 * r1, t1 * t1, r2 * r2, t2 * t2]
                u = ours["uncertainty"]
                d = Rotation.from_matrix(x_true[:3, :3] @ x[:3, :3].T).as_rotvec()
                dt = (x_true[:3, 3] - x[:3, 3]) * 1e3
                for k in range(3):
                    inside += abs(math.degrees(d[k])) <= 2 * u["rotation_deg_1sigma"][k]
                    inside += abs(dt[k]) <= 2 * u["translation_mm_1sigma"][k]
                    total += 2
            r1, t1, r2, t2 = np.sqrt(acc / max(args.seeds - refused, 1))
            cover = inside / total
            limit = 1.2 if frac > 0 else 1.03
            ok &= r1 / r2 <= limit and t1 / t2 <= limit and (frac > 0 or 0.93 <= cover <= 0.97)
            label = f"{int(frac * 100)} %" + (f" ({refused} refused)" if refused else "")
            print(f"| {setup} | {n} | {label} | {r1:.4f} | {r2:.4f} | {r1 / r2:.3f} | {t1:.3f} | {t2:.3f} | "
                  f"{t1 / t2:.3f} | {cover:.3f} |")
    print("\nTargets " + ("met." if ok else "MISSED."))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
