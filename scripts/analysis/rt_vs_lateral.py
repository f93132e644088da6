#!/usr/bin/env python3
"""How closely Rt_stag at a detected steady arm follows the wire's true lateral position there.

Usage: python3 scripts/analysis/rt_vs_lateral.py reproduce-quick/datasets/sc2_100

Reads the dataset folder's run records (runs/*.json): for every Table 4 row, the arm's
nominal lateral position (St_ct plus or minus St_amp, by the arm's side) plus its true
deviation, against the leading strip's Rt_stag there. Prints the least-squares gain (per
metre), the residual's standard deviation, and how far a 5 cm fault moves Rt_stag. Quoted in
docs/datasets.md (Table 4's extension).
"""
import glob
import json
import sys

import numpy as np


def main(folder: str) -> None:
    rows = []
    for path in sorted(glob.glob(f"{folder}/runs/*.json")):
        r = json.load(open(path))
        supports = sorted({a["x_m"] for a in r["arms"]})
        span = supports[1] - supports[0] if len(supports) > 1 else 55.0
        for t in r["table4"]:
            a = r["arms"][t["arm"]]
            k = round(a["x_m"] / span)
            side = 1.0 if k % 2 == 0 else -1.0  # the stagger starts on the right
            lateral = r["st_ct"] + side * r["st_amp"] + a["deviation_m"]
            rows.append((lateral, t["features"][0]))
    lateral, rt = np.array(rows).T
    gain, offset = np.polyfit(lateral, rt, 1)
    residual = rt - (gain * lateral + offset)
    print(f"{len(rt)} arms: Rt_stag = {gain:.2f}/m x lateral + {offset:.3f}")
    print(f"residual std {residual.std():.3f}; a 5 cm fault moves Rt_stag by {0.05 * gain:.2f}")


if __name__ == "__main__":
    main(sys.argv[1])
