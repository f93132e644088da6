#!/usr/bin/env python3
"""How Rt_stag scales with the strips' mass: the exponent p of |Rt| ∝ μ^p, μ the run's
strip-mass factor, from datasets the `panhead` binary makes (docs/robustness.md, "The
strip mass as a model input").

Usage:
  python3 scripts/analysis/mass_exponent.py nominal SPEED ...
      The nominal line (a centred 0.2 m zig-zag, no installation randomness, constant
      speed) with strips weighed 1 ± 0.2, 12 runs (seed 3) per speed; prints per strip the
      median over the arms of p for Table 4's Rt_stag at the arm, and p for Table 3's
      rt_std.
  python3 scripts/analysis/mass_exponent.py pair CLEAN_DIR MASS_DIR
      Two datasets of the same draws, the second with scattered strip masses (e.g. a
      `validate robustness` study's clean/ and mass_20pc/ Scenario 1 datasets); prints p
      of each Rt_stag feature of Table 3 from the ratio of the two, with the correlation.
  python3 scripts/analysis/mass_exponent.py exponents NOMINAL_DIR ...
      The setting `table3_mass_exponents` from the `nominal` mode's datasets (one per
      speed, e.g. $OUT/nominal_100 $OUT/nominal_200 $OUT/nominal_300): per dataset a row
      [speed_kmh, p of each rt_* and sawp_* column of Table 3, in the table's order],
      printed as TOML for a scenario's or profile's [setup].
  python3 scripts/analysis/mass_exponent.py scale NOMINAL_DIR DATASET_DIR OUT_CSV
      Fits p of every rt_* and sawp_* column of Table 3 on NOMINAL_DIR (the `nominal`
      mode's dataset at the speed), then writes DATASET_DIR's table3.csv with each of
      those columns multiplied by μ^−p, μ each run's true strip-mass factor: what a
      mass-scaled Table 3 would give a model search (`panhead ml cv --data OUT_CSV ...`).

The binary is $PANHEAD (default target/release/panhead), the folders go under $OUT
(default mass-exponent/); a rerun resumes the datasets already made.
"""
import glob
import json
import os
import subprocess
import sys

import numpy as np
import pandas as pd

PANHEAD = os.environ.get("PANHEAD", "target/release/panhead")
OUT = os.environ.get("OUT", "mass-exponent")

NOMINAL = (
    'name = "massnom"\nspeed_std_kmh = 0.0\nstrip_mass_scatter = 0.2\n[stagger]\n'
    'rule = "independent"\namplitude = [0.2, 0.2]\ncentre = [0.0, 0.0]\n[installation]\n'
    "steady_arm_lateral_std_ratio = 0.0\nmast_height_std = 0.0\ndropper_length_std = 0.0\n"
    "[installation.wear]\nmax_depth = 0.0\nrms_depth = 0.0\n"
)
FEATURES = ["rt_std", "rt_mean", "rt_rel_max_mean", "rt_rel_min_mean"]


def records(folder):
    return [json.load(open(p)) for p in sorted(glob.glob(folder + "/runs/*.json"))]


def exponent(mu, values):
    return np.polyfit(np.log(mu), np.log(np.abs(values)), 1)[0]


def nominal(speeds):
    os.makedirs(OUT, exist_ok=True)
    scenario = os.path.join(OUT, "nominal.toml")
    with open(scenario, "w") as f:
        f.write(NOMINAL)
    for speed in speeds:
        folder = os.path.join(OUT, f"nominal_{speed}")
        subprocess.run(
            [PANHEAD, "dataset", "generate", "--scenario", scenario, "--speed", speed,
             "--count", "12", "--seed", "3", "--out", folder],
            check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        recs = records(folder)
        mu = np.array([r["strip_mass_factor"] for r in recs])
        table3 = pd.read_csv(folder + "/table3.csv")
        parts = []
        for column, strip in enumerate(("leading", "trailing")):
            by_arm = {}
            for r, m in zip(recs, mu):
                for row in r["table4"]:
                    x = round(r["arms"][row["arm"]]["x_m"])
                    by_arm.setdefault(x, []).append((m, row["features"][column]))
            ps = [exponent(*np.array(v).T) for v in by_arm.values()
                  if len(v) >= 10 and min(abs(rt) for _, rt in v) > 0.2]
            parts.append(f"{strip}: at the arms p {np.median(ps):+.2f} "
                         f"(quartiles {np.percentile(ps, 25):+.2f} to {np.percentile(ps, 75):+.2f}), "
                         f"rt_std p {exponent(mu, table3[strip + '_rt_std']):+.2f}")
        print(f"{speed} km/h, mass factors {mu.min():.2f}-{mu.max():.2f}: " + "; ".join(parts))


def pair(clean_dir, mass_dir):
    clean = pd.read_csv(clean_dir + "/table3.csv")
    mass = pd.read_csv(mass_dir + "/table3.csv")
    if not np.allclose(clean["st_amp"], mass["st_amp"]):
        sys.exit("the two datasets do not hold the same draws")
    mu = np.array([r["strip_mass_factor"] for r in records(mass_dir)])
    for strip in ("leading", "trailing"):
        for feature in FEATURES:
            name = f"{strip}_{feature}"
            ratio = np.abs(mass[name] / clean[name])
            keep = np.abs(clean[name]) > 0.05
            x, y = np.log(mu[keep]), np.log(ratio[keep])
            p = np.polyfit(x, y, 1)
            resid = y - np.polyval(p, x)
            print(f"{name:26} p {p[0]:+.2f}, correlation {np.corrcoef(x, y)[0, 1]:+.2f}, "
                  f"log-ratio std {y.std():.3f} -> {resid.std():.3f} once scaled ({keep.sum()} runs)")


def scaled_columns(table):
    """Table 3's columns that a strip's mass scales (panhead_datasets::mass_scaled_columns)."""
    return [n for n in table.columns if "_rt_" in n or "_sawp_" in n]


def exponents(folders):
    rows = []
    for folder in folders:
        table = pd.read_csv(folder + "/table3.csv")
        recs = records(folder)
        mu = np.array([r["strip_mass_factor"] for r in recs])
        speed = np.mean([r["speed_kmh"] for r in recs])
        rows.append([round(speed, 3)] + [round(exponent(mu, table[n]), 4) for n in scaled_columns(table)])
    print("table3_mass_exponents = [")
    for row in rows:
        print("    [" + ", ".join(f"{v}" for v in row) + "],")
    print("]")


def scale(nominal_dir, dataset_dir, out_csv):
    nominal_table = pd.read_csv(nominal_dir + "/table3.csv")
    mu_nominal = np.array([r["strip_mass_factor"] for r in records(nominal_dir)])
    table = pd.read_csv(dataset_dir + "/table3.csv")
    mu = np.array([r.get("strip_mass_factor", 1.0) for r in records(dataset_dir)])
    for name in scaled_columns(table):
        table[name] = table[name] * mu ** -exponent(mu_nominal, nominal_table[name])
    table.to_csv(out_csv, index=False)


def main(argv):
    if len(argv) >= 2 and argv[0] == "nominal":
        nominal(argv[1:])
    elif len(argv) == 3 and argv[0] == "pair":
        pair(argv[1], argv[2])
    elif len(argv) >= 2 and argv[0] == "exponents":
        exponents(argv[1:])
    elif len(argv) == 4 and argv[0] == "scale":
        scale(argv[1], argv[2], argv[3])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
