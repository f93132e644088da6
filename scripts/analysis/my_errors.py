"""Where `M_y`'s per-arm error lies, and how far ranking the arms by it takes `M_SA`.

    python3 scripts/analysis/my_errors.py REPRODUCE_FOLDER

For each speed of a `panhead reproduce` folder: `M_y`'s out-of-fold deviation estimate on
Scenario 2's arms (`models/my_V.outcome.json`'s `leader_oof`, whose rows are Scenario 1's
Table 4 then Scenario 2's) against each arm's true deviation (the run records), split by
the size of the deviation and by the run's `St_amp`; the mean error along the deviation's
sign (negative: read towards zero); and the AUC-PR (average precision) of ranking the arms
by |estimate| alone, beside the same for the physics columns' mean. Needs scikit-learn.
"""
import csv
import glob
import json
import os
import sys

import numpy as np
from sklearn.metrics import average_precision_score


def main(folder):
    for v in ("100", "200", "300"):
        path = os.path.join(folder, "models", f"my_{v}.outcome.json")
        if not os.path.exists(path):
            continue
        o = json.load(open(path))
        sc1_rows = o["folder_rows"][0]
        oof = np.array(o["cv"]["leader_oof"], dtype=float)[sc1_rows:]
        ds = os.path.join(folder, "datasets", f"sc2_{v}")
        rows = list(csv.DictReader(open(os.path.join(ds, "table4.csv"))))
        records = {}
        for f in glob.glob(os.path.join(ds, "runs", "*.json")):
            r = json.load(open(f))
            records[r["index"]] = r
        dev, amp = [], []
        for row in rows:
            rec = records[int(float(row["run"]))]
            x = float(row["x_m"])
            arm = min(rec["arms"], key=lambda a: abs(a["x_m"] - x))
            dev.append(arm["deviation_m"])
            amp.append(rec["st_amp"])
        dev, amp = np.array(dev), np.array(amp)
        faulty = np.array([int(float(r["faulty"])) for r in rows])
        physics = np.array([(float(r["leading_rt_dev_m"]) + float(r["trailing_rt_dev_m"])) / 2
                            for r in rows])
        e = 1000 * (oof - dev)
        rms = lambda m: np.sqrt(np.mean(e[m] ** 2))
        big = np.abs(dev) > 0.03
        print(f"{v} km/h, {len(rows)} Sc2 arms ({faulty.sum()} faulty): M_y {rms(dev == dev):.1f} mm rms; "
              f"|deviation| > 3 cm {rms(big):.1f} mm, along its sign {np.mean(np.sign(dev[big]) * e[big]):+.1f} mm; "
              f"St_amp < 0.1 m {rms(amp < 0.1):.1f} mm, > 0.2 m {rms(amp > 0.2):.1f} mm; "
              f"AUC-PR ranking by |M_y| {average_precision_score(faulty, np.abs(oof)):.3f}, "
              f"by |physics| {average_precision_score(faulty, np.abs(physics)):.3f}")


if __name__ == "__main__":
    main(sys.argv[1])
