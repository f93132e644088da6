#!/usr/bin/env python3
"""Side by side, the headline figures of reproduce folders' results.json (St_amp, St_ct, M_SA,
M_y, physics columns, interval coverage at 100 / 200 / 300 km/h), one column per folder, as
the tables of docs/robustness.md.

Usage: python3 scripts/analysis/compare_quick.py DIR/results.json [DIR/results.json ...]
"""
import json
import sys


def show(path):
    r=json.load(open(path))
    out={}
    for k in ("st_amp","st_ct"):
        out[k+" CV mm"]=" / ".join(f"{r[k][v]['cv_rmse_mm']:.2f}" for v in ("100","200","300"))
        out[k+" Sc3 mm"]=" / ".join(f"{r[k][v]['sc3_rmse_mm']:.2f}" for v in ("100","200","300"))
    out["M_SA Sc2 CV AUC-PR"]=" / ".join(f"{r['sa'][v]['cv_aucpr']:.3f}" for v in ("100","200","300"))
    out["M_SA Sc3 AUC-PR"]=" / ".join(f"{r['sa'][v]['sc3_aucpr']:.3f}" for v in ("100","200","300"))
    a=r["arm_lateral"]
    out["M_y CV mm"]=" / ".join(f"{1000*a[v]['cv_deviation_rmse_m']:.1f}" for v in ("100","200","300"))
    out["M_y Sc3 mm"]=" / ".join(f"{1000*a[v]['sc3_deviation_rmse_m']:.1f}" for v in ("100","200","300"))
    out["physics Sc3 mm"]=" / ".join(f"{1000*a[v]['physics_deviation_rmse_m']:.1f}" for v in ("100","200","300"))
    out["interval coverage"]=" / ".join(f"{a[v]['interval_coverage']:.3f}" for v in ("100","200","300"))
    return out
if len(sys.argv) < 2:
    sys.exit(__doc__)
cols = [show(p) for p in sys.argv[1:]]
for k in cols[0]:
    print(f"| {k} | " + " | ".join(c[k] for c in cols) + " |")
