#!/usr/bin/env python3
"""Which band can calibrate a run's right/left gain ratio (docs/robustness.md, "A reference
below the rigid modes"): Scenario 1's draws (seed 3, every band named alike so all draw the
same runs), processed in one band at a time; Table 3's `rt_mean` of each strip fitted
across the runs as `a + b·St_ct + c·St_amp`, and the same for the SAWP band's `rt_mean`
less the candidate's (gain-free whatever the gains). Prints the slope b and the residual
in mm of centre (residual sd / b), and for each candidate its share k/(s - k) of the
calibrated mean (`setup.gain_wire_share`, the strip-mass estimate's correction).

Usage: python3 scripts/analysis/gain_reference.py SPEED COUNT [BAND ...]
  BAND is a name below; the first, `sawp`, is always run. `--sensors` records every run
  through realistic sensors (noise 0.1 m/s², ±5 % gains, 2 kHz, 16 bits over ±500 m/s²).
The binary is $PANHEAD (default target/release/panhead), the folders go under $OUT
(default gain-reference/); a rerun resumes the datasets already made.
"""
import csv
import os
import subprocess
import sys

import numpy as np

PANHEAD = os.environ.get("PANHEAD", "target/release/panhead")
OUT = os.environ.get("OUT", "gain-reference")
BANDS = {
    "sawp": (10.0, 35.3),  # the default SAWP band
    "ref": (0.7, 1.5),  # the gain reference's default
    "low": (1.5, 3.5),
    "rigid": (5.2, 6.2),  # between the strips' heave and roll modes
    "flex": (36.0, 44.0),
    "high": (60.0, 150.0),
}
SENSORS = ("[sensors]\nnoise_rms = 0.1\ngain_error = 0.05\nsampling_hz = 2000\n"
           "range_m_s2 = 500\nbits = 16\n")


def table3(band, speed, count, sensors):
    fmin, fmax = BANDS[band]
    tag = f"{band}_{speed}" + ("_sensors" if sensors else "")
    folder = os.path.join(OUT, tag)
    os.makedirs(OUT, exist_ok=True)
    with open(folder + ".toml", "w") as f:
        f.write('name = "bandexp"\n' + (SENSORS if sensors else "")
                + f"[setup.processing.band]\nfmin = {fmin}\nfmax = {fmax}\n"
                "dj = 0.0833333333333\n")
    subprocess.run(
        [PANHEAD, "dataset", "generate", "--scenario", folder + ".toml", "--speed", str(speed),
         "--count", str(count), "--seed", "3", "--out", folder],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(os.path.join(folder, "table3.csv"))))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def fit(y, t):
    x = np.c_[np.ones(len(y)), t["st_ct"], t["st_amp"]]
    c, *_ = np.linalg.lstsq(x, y, rcond=None)
    return c[1], 1000 * (y - x @ c).std() / abs(c[1])


def main(argv):
    sensors = "--sensors" in argv
    argv = [a for a in argv if a != "--sensors"]
    if len(argv) < 2:
        sys.exit(__doc__)
    speed, count = argv[0], argv[1]
    names = ["sawp"] + [b for b in argv[2:] if b != "sawp"]
    t = {b: table3(b, speed, count, sensors) for b in names}
    for b in names:
        for s in ("leading", "trailing"):
            slope, mm = fit(t[b][f"{s}_rt_mean"], t["sawp"])
            line = f"{speed} km/h {b:6} {s:8}: slope {slope:+.2f} per m, {mm:.1f} mm"
            if b != "sawp":
                k = slope
                d = t["sawp"][f"{s}_rt_mean"] - t[b][f"{s}_rt_mean"]
                slope, mm = fit(d, t["sawp"])
                # The share of the calibrated mean that this band reads of the wire,
                # k/(s - k): setup.gain_wire_share's rho for this band as the reference.
                line += (f"; sawp less {b}: slope {slope:+.2f}, {mm:.1f} mm; "
                         f"share {k / slope:+.4f}")
            print(line)


if __name__ == "__main__":
    main(sys.argv[1:])
