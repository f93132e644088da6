#!/usr/bin/env python3
"""Fig. 17-style dispersion of Rt_stag and the per-arm deviation error, from datasets the
`panhead` binary makes: the measurements of docs/lateral-signal.md.

Usage:
  python3 scripts/analysis/rt_dispersion.py fig17 SPEED [TOML LINE ...]
      Nominal 0.2 m centred stagger at constant speed, 30 runs (seed 5) for each case
      (vertical randomness only, lateral scatter only, both); prints the std across runs
      of Table 4's leading_rt at each arm, averaged over the arms, and the rms per-arm
      deviation error.
  python3 scripts/analysis/rt_dispersion.py arms SPEED COUNT VARIANT [TOML LINE ...]
      Issue #28's setup: Sc2 with disturbed_arms = 3, every variant named alike (seed 7);
      VARIANT is as_is, no_droppers or all_off. Prints the rms and robust (1.4826 MAD)
      per-arm deviation error, the false detections per run, the share of arms missed,
      the faulty arms detected and the arms placed on the comb of the spans, then the
      error of the found and of the placed arms apart.
  python3 scripts/analysis/rt_dispersion.py detections DATASET_DIR ...
      Every run with a false detection or a missed arm, with its St_amp and St_ct.
  python3 scripts/analysis/rt_dispersion.py sources SPEED [TOML LINE ...]
      Fig. 17's vertical randomness split by source on fig17's draws (30 runs, seed 5):
      all three, the dropper lengths alone, the mast heights alone, the wear alone; the
      std across runs of both strips' Rt_stag at the arms, averaged over the arms.

Extra TOML lines are appended to the scenario file, e.g.
  '[setup.processing.band]' 'fmin = 5.0' 'fmax = 50.0' 'dj = 0.0833333333333'
The binary is $PANHEAD (default target/release/panhead), the folders go under
$OUT (default rt-dispersion/); a rerun resumes the datasets already made.
"""
import glob
import json
import os
import subprocess
import sys

import numpy as np

PANHEAD = os.environ.get("PANHEAD", "target/release/panhead")
OUT = os.environ.get("OUT", "rt-dispersion")

FIG17_HEAD = (
    'name = "fig17"\nspeed_std_kmh = 0.0\n[stagger]\nrule = "independent"\n'
    "amplitude = [0.2, 0.2]\ncentre = [0.0, 0.0]\n"
)
NO_VERTICAL = (
    "[installation]\nmast_height_std = 0.0\ndropper_length_std = 0.0\n"
    "[installation.wear]\nmax_depth = 0.0\nrms_depth = 0.0\n"
)
FIG17_CASES = {
    "vertical": "[installation]\nsteady_arm_lateral_std_ratio = 0.0\n",
    "lateral": NO_VERTICAL,
    "both": "",
}


def vertical_only(masts, droppers, wear):
    """Fig. 17's vertical randomness with only the named sources left on."""
    text = "[installation]\nsteady_arm_lateral_std_ratio = 0.0\n"
    text += "" if masts else "mast_height_std = 0.0\n"
    text += "" if droppers else "dropper_length_std = 0.0\n"
    text += "" if wear else "[installation.wear]\nmax_depth = 0.0\nrms_depth = 0.0\n"
    return text


SOURCES = {
    "vertical": vertical_only(True, True, True),
    "droppers": vertical_only(False, True, False),
    "masts": vertical_only(True, False, False),
    "wear": vertical_only(False, False, True),
}
ARM_VARIANTS = {
    "as_is": "",
    "no_droppers": "[installation]\ndropper_length_std = 0.0\n",
    "all_off": "speed_std_kmh = 0.0\n" + NO_VERTICAL,
}


def generate(tag, text, speed, count, seed):
    folder = os.path.join(OUT, tag)
    os.makedirs(OUT, exist_ok=True)
    with open(folder + ".toml", "w") as f:
        f.write(text)
    subprocess.run(
        [PANHEAD, "dataset", "generate", "--scenario", folder + ".toml", "--speed", str(speed),
         "--count", str(count), "--seed", str(seed), "--out", folder],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return [json.load(open(p)) for p in sorted(glob.glob(folder + "/runs/*.json"))]


def deviation_errors(records, placed=None):
    """(estimate − truth) per Table 4 row, the estimate the mean of both strips' columns;
    with `placed` True or False, only the rows of arms placed on the comb, or found."""
    def is_placed(r, arm):
        return any(d["matched_arm"] == arm and d.get("placed", False) for d in r["detected"])
    return np.array([
        (row["features"][9] + row["features"][10]) / 2 - r["arms"][row["arm"]]["deviation_m"]
        for r in records for row in r["table4"]
        if placed is None or is_placed(r, row["arm"]) == placed
    ])


def fig17(speed, extra):
    for case, lines in FIG17_CASES.items():
        records = generate(f"fig17_{case}_{speed}", FIG17_HEAD + lines + extra, speed, 30, 5)
        std, mean_abs, kept = arm_std(records, 0)
        e = deviation_errors(records) * 1000
        print(f"{speed} km/h {case:8}: Rt_stag std at the arms {std:.3f}, mean |Rt_stag| "
              f"{mean_abs:.2f}, per-arm deviation error {np.sqrt(np.mean(e ** 2)):.1f} mm rms "
              f"({kept} arms)")


def arm_std(records, column):
    """The std across runs of a Table 4 column at each arm and its mean |value|, both
    averaged over the arms that at least 80 % of the runs detected, and their count."""
    by_arm = {}
    for r in records:
        for row in r["table4"]:
            by_arm.setdefault(round(r["arms"][row["arm"]]["x_m"]), []).append(row["features"][column])
    kept = [v for v in by_arm.values() if len(v) >= 0.8 * len(records)]
    std = np.mean([np.std(v, ddof=1) for v in kept])
    return std, np.mean([abs(np.mean(v)) for v in kept]), len(kept)


def sources(speed, extra):
    for case, lines in SOURCES.items():
        records = generate(f"sources_{case}_{speed}", FIG17_HEAD + lines + extra, speed, 30, 5)
        lead, trail = arm_std(records, 0)[0], arm_std(records, 1)[0]
        print(f"{speed} km/h {case:9}: Rt_stag std at the arms, leading {lead:.4f}, "
              f"trailing {trail:.4f}")


def arms(speed, count, variant, extra):
    text = 'name = "sc2noise"\ndisturbed_arms = 3\n' + ARM_VARIANTS[variant] + extra
    records = generate(f"arms_{variant}_{speed}", text, speed, count, 7)
    e = deviation_errors(records) * 1000
    robust = 1.4826 * np.median(np.abs(e - np.median(e)))
    false = np.mean([sum(d["matched_arm"] is None for d in r["detected"]) for r in records])
    found = [{d["matched_arm"] for d in r["detected"]} - {None} for r in records]
    arms_total = sum(len(r["arms"]) for r in records)
    missed = 100 * (1 - sum(len(f) for f in found) / arms_total)
    faulty = [(i in f) for r, f in zip(records, found) for i, a in enumerate(r["arms"]) if a["faulty"]]
    placed = sum(d.get("placed", False) and d["matched_arm"] is not None
                 for r in records for d in r["detected"])
    print(f"{speed} km/h {variant}: {np.sqrt(np.mean(e ** 2)):.1f} mm rms, robust {robust:.1f} mm, "
          f"{false:.2f} false detections per run, {missed:.1f} % of arms missed, "
          f"{sum(faulty)}/{len(faulty)} faulty arms detected, {placed} placed ({len(e)} arms)")
    for kind, rows in (("found", False), ("placed", True)):
        k = deviation_errors(records, rows) * 1000
        if len(k):
            print(f"  {kind}: {len(k)} arms, {np.sqrt(np.mean(k ** 2)):.1f} mm rms, "
                  f"worst {np.abs(k).max():.1f} mm")


def detections(folders):
    """Every run of dataset folders with a false detection or a missed arm, and its stagger."""
    for folder in folders:
        print(folder)
        for p in sorted(glob.glob(folder + "/runs/*.json")):
            r = json.load(open(p))
            false = sum(d["matched_arm"] is None for d in r["detected"])
            missed = len(r["arms"]) - len({d["matched_arm"] for d in r["detected"]} - {None})
            if false or missed:
                print(f"  run {r['index']}: St_amp {r['st_amp']:.3f} m, St_ct {r['st_ct']:.3f} m, "
                      f"{false} false, {missed} missed")


def main(argv):
    if len(argv) >= 2 and argv[0] == "fig17":
        fig17(argv[1], "\n".join(argv[2:]) + "\n")
    elif len(argv) >= 4 and argv[0] == "arms":
        arms(argv[1], argv[2], argv[3], "\n".join(argv[4:]) + "\n")
    elif len(argv) >= 2 and argv[0] == "sources":
        sources(argv[1], "\n".join(argv[2:]) + "\n")
    elif len(argv) >= 2 and argv[0] == "detections":
        detections(argv[1:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
