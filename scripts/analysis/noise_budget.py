#!/usr/bin/env python3
"""Issue #28's noise budget: the per-arm deviation error of Table 4's physics columns with
each source of error switched off (or each processing setting changed) one at a time, on
the same draws, at one speed.

Usage:
  python3 scripts/analysis/noise_budget.py SPEED COUNT [VARIANT ...]
      Sc2 with disturbed_arms = 3 (`name = "sc2noise"`, so every variant draws the same
      stagger, faults and installation; seed 7), COUNT runs per variant. Prints, per
      variant, the rms error of leading_rt_dev_m, of trailing_rt_dev_m and of their mean
      against each arm's true deviation (mm), the robust sigma (1.4826 MAD) of the mean,
      and the false detections per run. Default: every variant below.

  python3 scripts/analysis/noise_budget.py pooled FOLDER ...
      For each dataset folder: the error by |nominal y| band, and what one calibration
      `y = y0 tanh(rt/g)` per strip, fitted to every arm of the folder at once (in-sample:
      a bound on what a fixed, speed-aware calibration could give), leaves in the arms'
      lateral positions, against today's per-run gain.

  python3 scripts/analysis/noise_budget.py fixed SPEED COUNT
      The same Sc2 draws (seed 7, as made by the first form) read with one calibration
      `y = y0 tanh(rt/g)` per strip fitted on a nominal line instead of each run's own
      gain: the calibration's runs have every source of randomness off and other draws
      (seed 11), so the comparison is out of sample.

The binary is $PANHEAD (default target/release/panhead); folders go under $OUT (default
noise-budget/); a rerun resumes the datasets already made.
"""
import glob
import json
import os
import subprocess
import sys

import numpy as np

PANHEAD = os.environ.get("PANHEAD", "target/release/panhead")
OUT = os.environ.get("OUT", "noise-budget")

VERTICAL_OFF = ("mast_height_std = 0.0\ndropper_length_std = 0.0\n",
                "[installation.wear]\nmax_depth = 0.0\nrms_depth = 0.0\n")
# (top-level keys, tables): top-level keys must come before any table in TOML.
VARIANTS = {
    "as_is": ("", ""),
    "no_wear": ("", "[installation.wear]\nmax_depth = 0.0\nrms_depth = 0.0\n"),
    "no_masts": ("", "[installation]\nmast_height_std = 0.0\n"),
    "no_droppers": ("", "[installation]\ndropper_length_std = 0.0\n"),
    "no_lateral_scatter": ("", "[installation]\nsteady_arm_lateral_std_ratio = 0.0\n"),
    "no_speed_scatter": ("speed_std_kmh = 0.0\n", ""),
    "all_off": ("speed_std_kmh = 0.0\n",
                "[installation]\nsteady_arm_lateral_std_ratio = 0.0\n" + VERTICAL_OFF[0]
                + VERTICAL_OFF[1]),
    "window_2.5m": ("", "[setup.processing.window]\nlength = 2.5\n"),
    "window_10m": ("", "[setup.processing.window]\nlength = 10.0\n"),
    "dt_half": ("", "[setup.integration]\ndt = 0.000125\n"),
    # The strips' modal damping doubled (default 0.02, `FlexibleConfig`).
    "damping_x2": ("", "[setup.pantograph]\nmodal_damping = 0.04\n"),
}


def generate(tag, text, speed, count):
    return generate_seed(tag, text, speed, count, 7)


def generate_seed(tag, text, speed, count, seed):
    folder = os.path.join(OUT, f"{tag}_{speed}")
    os.makedirs(OUT, exist_ok=True)
    with open(folder + ".toml", "w") as f:
        f.write(text)
    subprocess.run(
        [PANHEAD, "dataset", "generate", "--scenario", folder + ".toml", "--speed", str(speed),
         "--count", str(count), "--seed", str(seed), "--out", folder],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return [json.load(open(p)) for p in sorted(glob.glob(folder + "/runs/*.json"))]


def errors(records, column):
    """(estimate - truth) per Table 4 row in mm: column 9 leading, 10 trailing, None mean."""
    _, _, _, dev, dev_l, dev_t = arm_rows(records)
    est = {9: dev_l, 10: dev_t, None: (dev_l + dev_t) / 2}[column]
    return 1000 * (est - dev)


CALIBRATION = ('name = "sc2cal"\ndisturbed_arms = 3\nspeed_std_kmh = 0.0\n'
               "[installation]\nsteady_arm_lateral_std_ratio = 0.0\n" + VERTICAL_OFF[0]
               + VERTICAL_OFF[1])


def arm_rows(records):
    """Per Table 4 row: leading_rt, trailing_rt, nominal y, true deviation, and the two
    physics columns."""
    return np.array([(row["features"][0], row["features"][1], row["features"][8],
                      r["arms"][row["arm"]]["deviation_m"], row["features"][9],
                      row["features"][10])
                     for r in records for row in r["table4"]]).T


def fit_tanh(rt, y):
    """(rms, y0, g) of the best `y = y0 tanh(rt/g)` on a grid."""
    return min((np.sqrt(np.mean((y0 * np.tanh(rt / g) - y) ** 2)), y0, g)
               for y0 in np.linspace(0.2, 1.0, 81) for g in np.linspace(0.5, 8.0, 151))


def fixed(speed, count):
    cal = arm_rows(generate_seed("calibration", CALIBRATION, speed, count, 11))
    fits = [fit_tanh(cal[s], cal[2] + cal[3]) for s in (0, 1)]
    rt_l, rt_t, nominal, dev, dev_l, dev_t = arm_rows(generate("as_is", 'name = "sc2noise"\ndisturbed_arms = 3\n', speed, count))
    est = [f[1] * np.tanh(rt / f[2]) - nominal for f, rt in zip(fits, (rt_l, rt_t))]
    robust = lambda e: 1.4826 * np.median(np.abs(e - np.median(e)))
    today = 1000 * ((dev_l + dev_t) / 2 - dev)
    new = 1000 * ((est[0] + est[1]) / 2 - dev)
    print(f"{speed} km/h: calibration leading y0 = {fits[0][1]:.2f} m, g = {fits[0][2]:.2f}; "
          f"trailing y0 = {fits[1][1]:.2f} m, g = {fits[1][2]:.2f}")
    print(f"  per-run gain (today): {np.sqrt(np.mean(today ** 2)):.1f} mm rms, robust {robust(today):.1f}")
    print(f"  fixed calibration: {np.sqrt(np.mean(new ** 2)):.1f} mm rms, robust {robust(new):.1f} "
          f"(leading alone {np.sqrt(np.mean((1000 * (est[0] - dev)) ** 2)):.1f}, trailing alone "
          f"{np.sqrt(np.mean((1000 * (est[1] - dev)) ** 2)):.1f})")


def pooled(folders):
    for folder in folders:
        records = [json.load(open(p)) for p in sorted(glob.glob(folder + "/runs/*.json"))]
        rt_l, rt_t, nominal, dev, dev_l, dev_t = arm_rows(records)
        y = nominal + dev
        today = 1000 * ((dev_l + dev_t) / 2 - dev)
        print(f"{folder}: {len(y)} arms, today's mean of both strips "
              f"{np.sqrt(np.mean(today ** 2)):.1f} mm rms")
        for lo, hi in ((0, 0.05), (0.05, 0.1), (0.1, 0.2), (0.2, 0.3)):
            m = (abs(nominal) >= lo) & (abs(nominal) < hi)
            if m.any():
                print(f"  |nominal y| {lo:.2f}-{hi:.2f} m: {m.sum()} arms, "
                      f"{np.sqrt(np.mean(today[m] ** 2)):.1f} mm rms")
        for name, rt in (("leading", rt_l), ("trailing", rt_t)):
            best = fit_tanh(rt, y)
            print(f"  one calibration, {name}: {1000 * best[0]:.1f} mm rms "
                  f"(y0 = {best[1]:.2f} m, g = {best[2]:.2f})")


def main(argv):
    if len(argv) >= 2 and argv[0] == "pooled":
        return pooled(argv[1:])
    if len(argv) == 3 and argv[0] == "fixed":
        return fixed(argv[1], argv[2])
    if len(argv) < 2:
        sys.exit(__doc__)
    speed, count = argv[0], argv[1]
    names = argv[2:] or list(VARIANTS)
    print(f"| Sc2, {count} runs at {speed} km/h | leading | trailing | mean of both | "
          f"robust σ of the mean | false detections per run |")
    print("|---|---|---|---|---|---|")
    for name in names:
        top, tables = VARIANTS[name]
        text = 'name = "sc2noise"\ndisturbed_arms = 3\n' + top + tables
        records = generate(name, text, speed, count)
        rms = [np.sqrt(np.mean(errors(records, c) ** 2)) for c in (9, 10, None)]
        e = errors(records, None)
        robust = 1.4826 * np.median(np.abs(e - np.median(e)))
        false = np.mean([sum(d["matched_arm"] is None for d in r["detected"]) for r in records])
        print(f"| {name} | {rms[0]:.1f} mm | {rms[1]:.1f} mm | {rms[2]:.1f} mm | "
              f"{robust:.1f} mm | {false:.2f} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
