#!/usr/bin/env python3
"""The time-step study of docs/interaction-solver.md: one run per speed at 0.25, 0.5 and 1 ms.

Usage: python3 scripts/analysis/time_step.py [PANHEAD] [WORKDIR]
(defaults: target/release/panhead, /tmp/panhead-dt). Runs `panhead simulate` nine times
(about 20 s on two cores) and prints, against 0.25 ms, the median and largest relative
change of the 36 Table 3 features, the largest change of the leading strip's Rt_stag, the
median change of its right sensor's SAWP and the steady arms detected.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pandas as pd

panhead = sys.argv[1] if len(sys.argv) > 1 else "target/release/panhead"
work = sys.argv[2] if len(sys.argv) > 2 else "/tmp/panhead-dt"
os.makedirs(work, exist_ok=True)
steps = ["0.00025", "0.0005", "0.001"]


def run(speed, dt):
    out = f"{work}/r_{speed}_{dt}"
    config = f"{out}.toml"
    with open(config, "w") as f:
        f.write(f"speed_kmh = {speed}.0\nst_amp = 0.2\nst_ct = 0.03\nseed = 7\n")
        f.write(f"[setup.integration]\ndt = {dt}\n")
    subprocess.run([panhead, "simulate", "--config", config, "--out", out], check=True,
                   stdout=subprocess.DEVNULL)
    return json.load(open(f"{out}/summary.json")), pd.read_csv(f"{out}/windows.csv")


for speed in [100, 200, 300]:
    (base, wb) = run(speed, steps[0])
    for dt in steps[1:]:
        s, w = run(speed, dt)
        rel = {k: abs(s["features"][k] - v) / max(abs(v), 1e-12) for k, v in base["features"].items()}
        worst = max(rel, key=rel.get)
        n = min(len(w), len(wb))
        d_rt = np.max(np.abs(w.rt_leading.values[:n] - wb.rt_leading.values[:n]))
        d_sawp = np.median(np.abs(w.sawp_leading_right.values[:n] / wb.sawp_leading_right.values[:n] - 1))
        print(f"{speed} km/h, dt {dt}: median {100 * np.median(list(rel.values())):.2f} %, "
              f"largest {100 * rel[worst]:.1f} % ({worst}), max |dRt| {d_rt:.3f}, "
              f"median SAWP {100 * d_sawp:.2f} %, detected {len(s['detected'])} vs {len(base['detected'])}")
