"""The phase of the span-period component of each strip's heave acceleration, run by run.

    panhead dataset generate --scenario sc1 --speed V --count 12 --seed 2022 \
        --keep-signals --out DIR
    python3 scripts/analysis/heave_phase.py DIR [SPAN]

For each run of DIR (its signals/*.csv), the least-squares cosine of period SPAN (m,
default 55) through each strip's heave acceleration (the mean of its right and left
sensors) over the evaluated section, against the pantograph centre's position: where it
peaks after a support (m) and its amplitude (m/s²), beside the run's St_amp. The spread of
the peak across runs is how far the stagger and the installation's randomness move the
comb of steady arms that `detection_heave_lag` places (docs/lateral-signal.md).
"""
import glob
import json
import sys

import numpy as np


def main(folder, span=55.0):
    peaks = []
    for path in sorted(glob.glob(folder + "/signals/*.csv")):
        a = np.loadtxt(path, delimiter=",", skiprows=1)
        x = a[:, 1]
        inside = (x > span) & (x < x.max() - span)
        run = json.load(open(path.replace("signals", "runs").replace(".csv", ".json")))
        t = 2 * np.pi * x[inside] / span
        basis = np.column_stack([np.ones_like(t), np.cos(t), np.sin(t)])
        cells = []
        for name, (r, l) in (("leading", (5, 6)), ("trailing", (7, 8))):
            heave = 0.5 * (a[inside, r] + a[inside, l])
            _, c, s = np.linalg.lstsq(basis, heave, rcond=None)[0]
            peak = (np.arctan2(s, c) * span / (2 * np.pi)) % span
            cells.append(f"{name} peak {peak:6.2f} m, amplitude {np.hypot(c, s):.3f} m/s²")
            if name == "leading":
                peaks.append(peak)
        print(f"St_amp {run['st_amp']:.3f} m: " + " | ".join(cells))
    if peaks:
        p = np.array(peaks)
        print(f"leading peak over {len(p)} runs: mean {p.mean():.2f} m, "
              f"std {p.std(ddof=1) if len(p) > 1 else 0.0:.2f} m, "
              f"range {p.min():.2f}-{p.max():.2f} m")


if __name__ == "__main__":
    main(sys.argv[1], *(float(v) for v in sys.argv[2:3]))
