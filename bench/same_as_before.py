#!/usr/bin/env python3
"""General runs solved by two builds of the command: the largest difference of X's entries and of its
1σ (mm). Simulated arm runs, both setups, 8, 20 and 100 stations, five seeds each, the robot's noise
dominant, the sensor's, and 20 % outliers. Usage:
python3 bench/same_as_before.py OLD_BINARY NEW_BINARY
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

NOISES = (
    ["--rot-noise-deg", "0.03", "--trans-noise-mm", "0.2", "--robot-rot-noise-deg", "0.1", "--robot-trans-noise-mm", "0.5"],
    ["--rot-noise-deg", "0.2", "--trans-noise-mm", "1", "--robot-rot-noise-deg", "0.02", "--robot-trans-noise-mm", "0.1"],
    ["--rot-noise-deg", "0.1", "--trans-noise-mm", "0.5", "--outliers", "0.2"],
)


def main():
    old, new = sys.argv[1], sys.argv[2]
    worst_x = worst_sigma = 0.0
    runs = 0
    with tempfile.TemporaryDirectory() as d:
        csv = os.path.join(d, "s.csv")
        for setup in ("eye-in-hand", "eye-to-hand"):
            for noise in NOISES:
                for n in ("8", "20", "100"):
                    for seed in range(5):
                        subprocess.run([old, "simulate", "--stations", n, "--setup", setup, "--seed", str(seed), *noise,
                                        "--out", csv, "--force"], check=True, capture_output=True)
                        a, b = (json.loads(subprocess.run([binary, "solve", csv, "--setup", setup, "--format", "json",
                                                           "--no-cross-validation"], check=True,
                                                          capture_output=True).stdout) for binary in (old, new))
                        worst_x = max(worst_x, np.abs(np.array(a["transform"]["matrix"]) -
                                                      np.array(b["transform"]["matrix"])).max())
                        worst_sigma = max(worst_sigma, np.abs(np.array(a["uncertainty"]["translation_mm_1sigma"]) -
                                                              np.array(b["uncertainty"]["translation_mm_1sigma"])).max())
                        runs += 1
    print(f"{runs} runs; largest difference: X's entries {worst_x:g}, its 1σ {worst_sigma:g} mm")


if __name__ == "__main__":
    main()
