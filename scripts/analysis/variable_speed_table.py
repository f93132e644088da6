#!/usr/bin/env python3
"""The variable-speed table of docs/recordings.md from variable_speed.sh's scores.csv."""
import csv
import sys

LABELS = {
    "constant": "constant (the profile's Sc3)",
    "ramp_plus10": "ramp +10 % (V·0.95 → V·1.05)",
    "ramp_plus20": "ramp +20 % (V·0.90 → V·1.10)",
    "ramp_minus20": "ramp −20 % (braking V·1.10 → V·0.90)",
    "sine_10": "sine ±10 %, 220 m wavelength",
}

rows = list(csv.DictReader(open(sys.argv[1])))
get = {(r["variation"], r["speed_kmh"], r["model"]): r for r in rows}
speeds = sorted({r["speed_kmh"] for r in rows}, key=float)
print("| speed variation | " + " | ".join(
    f"{m} {v} km/h" for m in ["St_amp RMSE (mm)", "St_ct RMSE (mm)", "M_SA AUC-PR"] for v in speeds) + " |")
print("|---" * (1 + 3 * len(speeds)) + "|")
for var, label in LABELS.items():
    cells = []
    for m, key, scale in [("st_amp", "rmse_m", 1e3), ("st_ct", "rmse_m", 1e3), ("sa", "aucpr", 1.0)]:
        for v in speeds:
            r = get.get((var, v, m))
            cells.append("" if r is None or not r[key] else
                         (f"{float(r[key]) * scale:.1f}" if scale != 1.0 else f"{float(r[key]):.3f}"))
    print(f"| {label} | " + " | ".join(cells) + " |")
