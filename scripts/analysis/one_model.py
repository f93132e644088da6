#!/usr/bin/env python3
"""One model for a train whatever its speed does (issue #30, docs/robustness.md).

Scores the stagger models of each realistic level of a `panhead validate robustness`
folder on every realistic level's Scenario 3 (held out from every level's training: its
draws are Scenario 3's, the models learn from Scenarios 1 and 2), so that a model trained
at constant speed, one trained braking and one trained on runs that each draw their own
ramp (`realistic_mixed`) meet the same recordings.

    python3 scripts/analysis/one_model.py SWEEP_DIR [PANHEAD]

PANHEAD defaults to target/release/panhead. Prints a Markdown table of St_amp and St_ct
RMSE (mm) per model level (rows) and recording level (columns) at each speed.
"""
import json
import os
import subprocess
import sys

LEVELS = ["realistic", "realistic_braking", "realistic_accelerating", "realistic_sine",
          "realistic_mixed"]
SPEEDS = ["100", "200", "300"]


def score(panhead, model, data):
    out = subprocess.run([panhead, "ml", "score", "--model", model, "--data", data, "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["rmse"]


def main():
    sweep = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    panhead = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "../../target/release/panhead")
    levels = [l for l in LEVELS if os.path.isdir(os.path.join(sweep, l, "models"))]
    for target in ["st_amp", "st_ct"]:
        print(f"\n{target} RMSE on Scenario 3 (mm), 100 / 200 / 300 km/h\n")
        print("| model trained on | " + " | ".join(f"recorded {l}" for l in levels) + " |")
        print("|---" * (1 + len(levels)) + "|")
        for m in levels:
            cells = []
            for d in levels:
                vals = []
                for v in SPEEDS:
                    model = os.path.join(sweep, m, "models", f"{target}_{v}.model.json")
                    data = os.path.join(sweep, d, "datasets", f"sc3_{v}", "table3.csv")
                    vals.append(f"{score(panhead, model, data) * 1e3:.2f}")
                cells.append(" / ".join(vals))
            print(f"| {m} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
