#!/usr/bin/env python3
"""Rt_stag's scatter at the steady arms against the SAWP band, read again from kept
signals by an independent NumPy Morlet transform: the measurement behind
docs/lateral-signal.md's "What is left at speed".

Usage:
  python3 scripts/analysis/band_scan.py DATASET_DIR [FMIN:FMAX ...]
      DATASET_DIR made by `panhead dataset generate ... --keep-signals` (CSV signals).
      For each band (default 10.0:35.3 10.0:33.0 10.0:30.0 10.0:25.0 10.0:20.0) prints
      the std across runs of the leading strip's Rt_stag in the 5 m window nearest each
      arm (hop 1.25 m), averaged over the arms, and its mean |Rt_stag|, for two readings:
      `band`, the paper's log10 of the band-summed powers, and `per-scale`, the mean over
      the scales of each scale's log10 power ratio.

  python3 scripts/analysis/band_scan.py forces DATASET_DIR
      At 10.0-35.3 Hz: the correlation across the runs, arm by arm (each arm's mean taken
      out), of the leading strip's band-summed Rt_stag with the log in-band power of its
      contact force, the log of the trailing strip's force power over it, and the
      leading force spectrum's centroid (log frequency), in the window nearest each arm.

The transform is the Torrence & Compo Morlet (omega0 = 6, scales dj = 1/12 apart, power
|W|^2/s); it is not panhead's code, so the `band` column cross-checks Table 4's
`leading_rt` (same draws, near the same windows).
"""
import glob
import json
import sys

import numpy as np

W0 = 6.0
FOURIER = 4 * np.pi / (W0 + np.sqrt(2 + W0**2))


def scales(fmin, fmax, dj=1 / 12):
    s0 = 1 / (FOURIER * fmax)
    n = int(np.floor(np.log2(fmax / fmin) / dj))
    return s0 * 2 ** (dj * np.arange(n + 1))


def power(x, dt, sc):
    """|W(s, t)|^2 / s for each scale, by FFT (zero-padded to twice the length)."""
    n = len(x)
    npad = 1 << int(np.ceil(np.log2(2 * n)))
    spectrum = np.fft.fft(x - x.mean(), npad)
    w = 2 * np.pi * np.fft.fftfreq(npad, dt)
    out = np.empty((len(sc), n))
    for j, s in enumerate(sc):
        daughter = np.pi**-0.25 * np.sqrt(2 * np.pi * s / dt) * np.exp(-((s * w - W0) ** 2) / 2)
        out[j] = np.abs(np.fft.ifft(spectrum * daughter * (w > 0))[:n]) ** 2 / s
    return out


def windows(x_m, values, length=5.0, hop=1.25):
    starts = np.arange(x_m[0], x_m[-1] - length, hop)
    lo, hi = np.searchsorted(x_m, starts), np.searchsorted(x_m, starts + length)
    c = np.cumsum(np.concatenate([np.zeros((values.shape[0], 1)), values], axis=1), axis=1)
    return starts + length / 2, (c[:, hi] - c[:, lo]) / (hi - lo)


def kept_runs(folder):
    """Each run of a dataset with kept signals: its record, a column getter and the step."""
    for path in sorted(glob.glob(folder + "/signals/*.csv")):
        index = int(path.split("/")[-1][:7])
        record = json.load(open(f"{folder}/runs/{index:07d}.json"))
        with open(path) as f:
            names = f.readline().strip().split(",")
        d = np.loadtxt(path, delimiter=",", skiprows=1)
        t = d[:, names.index("t_s")]
        yield record, lambda name, d=d, names=names: d[:, names.index(name)], t[1] - t[0]


def arm_windows(record, centre):
    """Each arm's nearest window, leaving out the arms within the transform's edge effects."""
    for arm in record["arms"]:
        k = int(np.argmin(np.abs(centre - arm["x_m"])))
        if 8 <= k <= len(centre) - 8:
            yield round(arm["x_m"]), k


def scan(folder, fmin, fmax):
    sc = scales(fmin, fmax)
    readings = {"band": {}, "per-scale": {}}
    for record, column, dt in kept_runs(folder):
        x_m = column("x_m")
        centre, right = windows(x_m, power(column("acc_leading_right"), dt, sc))
        _, left = windows(x_m, power(column("acc_leading_left"), dt, sc))
        band = np.log10(right.sum(0) / left.sum(0))
        per_scale = np.mean(np.log10(right / left), axis=0)
        for arm, k in arm_windows(record, centre):
            readings["band"].setdefault(arm, []).append(band[k])
            readings["per-scale"].setdefault(arm, []).append(per_scale[k])
    out = []
    for kind, by_arm in readings.items():
        most = max(len(v) for v in by_arm.values())
        kept = [v for v in by_arm.values() if len(v) >= 0.8 * most]
        std = np.mean([np.std(v, ddof=1) for v in kept])
        level = np.mean([abs(np.mean(v)) for v in kept])
        out.append(f"{kind} std {std:.4f} |mean| {level:.2f}")
    print(f"{fmin:.1f}-{fmax:.1f} Hz: " + "; ".join(out) + f" ({len(kept)} arms)", flush=True)


def forces(folder, fmin=10.0, fmax=35.3):
    sc = scales(fmin, fmax)
    by_arm = {}
    for record, column, dt in kept_runs(folder):
        x_m = column("x_m")
        powers = [windows(x_m, power(column(c), dt, sc)) for c in
                  ("force_leading_n", "force_trailing_n", "acc_leading_right", "acc_leading_left")]
        centre = powers[0][0]
        lead, trail, right, left = (p[1] for p in powers)
        for arm, k in arm_windows(record, centre):
            rt = np.log10(right[:, k].sum() / left[:, k].sum())
            weights = lead[:, k] / lead[:, k].sum()
            by_arm.setdefault(arm, []).append((
                rt, np.log10(lead[:, k].sum()), np.log10(trail[:, k].sum() / lead[:, k].sum()),
                np.sum(weights * np.log(1 / sc))))
    dev = np.concatenate([np.array(v) - np.mean(v, axis=0) for v in by_arm.values() if len(v) >= 5])
    print(f"Rt_stag at the arms: std {dev[:, 0].std():.4f} ({len(dev)} arm readings)")
    for j, name in enumerate(("the leading force's in-band power (log)",
                              "the trailing force's power over the leading's (log)",
                              "the leading force spectrum's centroid"), 1):
        print(f"  correlation with {name}: {np.corrcoef(dev[:, 0], dev[:, j])[0, 1]:+.2f}")


def main(argv):
    if not argv:
        sys.exit(__doc__)
    if argv[0] == "forces" and len(argv) == 2:
        forces(argv[1])
        return
    bands = argv[1:] or ["10.0:35.3", "10.0:33.0", "10.0:30.0", "10.0:25.0", "10.0:20.0"]
    for b in bands:
        fmin, fmax = (float(v) for v in b.split(":"))
        scan(argv[0], fmin, fmax)


if __name__ == "__main__":
    main(sys.argv[1:])
