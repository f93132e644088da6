#!/usr/bin/env python3
"""Makes docs/examples/recording.csv (and its sidecar) from `panhead simulate`'s signals.

A recorder samples at 1 kHz, not at the solver's 4 kHz: each sample here is the mean of
four solver samples (a boxcar, whose nulls at 1, 2 and 3 kHz keep aliases out of the
5-50 Hz band: its gain at 50 Hz is 0.9988), rounded to 6 significant digits. Only the
recording's columns are kept; the sidecar carries the line's support positions.

    panhead simulate --config docs/examples/recording.toml --out /tmp/example
    python3 scripts/examples/make_recording.py /tmp/example/signals.csv docs/examples/recording.csv
"""
import csv
import json
import sys

COLUMNS = ["t_s", "x_m", "acc_leading_right", "acc_leading_left",
           "acc_trailing_right", "acc_trailing_left"]
FACTOR = 4


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    out = []
    for k in range(len(rows) // FACTOR):
        block = rows[k * FACTOR:(k + 1) * FACTOR]
        mean = {c: sum(float(r[c]) for r in block) / FACTOR for c in COLUMNS}
        out.append([f"{mean[c]:.6g}" if c.startswith("acc") else f"{mean[c]:.7g}"
                    for c in COLUMNS])
    # Times are the blocks' centres on an exact 1 ms grid (the mean of four 0.25 ms steps).
    for k, row in enumerate(out):
        row[0] = f"{float(rows[0]['t_s']) + (k * FACTOR + 1.5) * 2.5e-4:.6f}"
    with open(dst, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(COLUMNS)
        w.writerows(out)
    with open(dst + ".json", "w") as f:
        json.dump({"supports_m": [55.0 * i for i in range(15)]}, f)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
