#!/usr/bin/env python3
"""The single-precision lever of docs/interaction-solver.md: simulate's outputs of the f64
build and of a build with f32_emulation.patch (the factor and each triangular pass's
output rounded to float32), compared on contact force, strip accelerations and Table 3,
the features' differences against their run-to-run spread in a Scenario 1 dataset.

    python3 scripts/analysis/f32_emulation.py F64_DIR F32_DIR SC1_TABLE3.csv
"""
import csv
import json
import sys


def col(path, name):
    with open(path, newline="") as f:
        return [float(r[name]) for r in csv.DictReader(f)]


def main(a, b, table):
    out = {}
    for name in ["force_leading_n", "acc_leading_right", "acc_trailing_left"]:
        x, y = col(f"{a}/signals.csv", name), col(f"{b}/signals.csv", name)
        peak = max(abs(v) for v in x)
        out[name] = max(abs(p - q) for p, q in zip(x, y)) / peak
    fa = json.load(open(f"{a}/summary.json"))["features"]
    fb = json.load(open(f"{b}/summary.json"))["features"]
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    worst = (0.0, "")
    for k in fa:
        vals = [float(r[k]) for r in rows]
        m = sum(vals) / len(vals)
        sd = (sum((v - m) ** 2 for v in vals) / len(vals)) ** 0.5
        ratio = abs(fa[k] - fb[k]) / sd if sd > 0 else 0.0
        worst = max(worst, (ratio, k))
    out["worst_feature_change_over_spread"] = worst
    print(json.dumps(out))


if __name__ == "__main__":
    main(*sys.argv[1:4])
