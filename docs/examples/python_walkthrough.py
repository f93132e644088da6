"""From a recording to Rt_stag, steady arms and features, in Python (docs/python.md).

Run from the repository root, with the wheel installed:
    python docs/examples/python_walkthrough.py [OUT.png]
It prints the steady arms found and a few Table 3 features, and with matplotlib draws
Rt_stag of both strips with the arms found (OUT.png, default rt_stag.png).
"""

import json
import sys

import numpy as np

import panhead

# 1. The recording: 1 kHz, four strip accelerations and the pantograph's position.
rec = np.genfromtxt("docs/examples/recording.csv", delimiter=",", names=True)
supports = json.load(open("docs/examples/recording.csv.json"))["supports_m"]
dt = float(np.median(np.diff(rec["t_s"])))
# The measured section: half a span past the first support to half a span before the last.
section = (supports[0] + 27.5, supports[-1] - 27.5)

# 2. SAWP of each sensor over the study's band, window means in the distance domain, and
#    Rt_stag per strip; each strip lies 0.25 m off the pantograph's centre.
strips, rt = {}, {}
for strip, shift in (("leading", 0.25), ("trailing", -0.25)):
    # Fields of a structured array are strided views: the binding takes contiguous ones.
    x = np.ascontiguousarray(rec["x_m"]) + shift
    means = []
    for side in ("right", "left"):
        sawp = panhead.sawp(np.ascontiguousarray(rec[f"acc_{strip}_{side}"]), dt,
                            band=panhead.DEFAULT_BAND)
        centres, m = panhead.window_means(sawp, x, section=section)
        means.append(m)
    strips[strip] = tuple(means)
    rt[strip] = np.log10(means[0] / means[1])

# 3. Steady arms on the leading strip's Rt_stag, one per 55 m span.
arms = panhead.features.detect_steady_arms(rt["leading"], centres[0], span=55.0)
print(f"{len(arms)} steady arms:", ", ".join(f"{a['position']:.1f} m ({a['kind']})" for a in arms))

# 4. Table 3 (18 features per strip) and Table 4 at the arms (nominal stagger 0.22 m, -0.05 m).
t3 = panhead.features.table3(strips)
print({k: round(v, 3) for k, v in list(t3.items())[:4]})
t4 = panhead.features.table4(strips["leading"], strips["trailing"], arms, 0.22, -0.05)
print("leading Rt_stag at the arms:", np.round(t4["leading_rt"], 2))

# 5. A figure, where matplotlib is installed.
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
fig, ax = plt.subplots(figsize=(9, 3))
for strip in rt:
    ax.plot(centres, rt[strip], label=strip)
ax.plot([a["position"] for a in arms], [rt["leading"][a["window"]] for a in arms], "k|", ms=14,
        label="steady arms found")
ax.set_xlabel("position along the line (m)")
ax.set_ylabel("Rt_stag")
ax.legend(ncol=3, loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "rt_stag.png", dpi=120)
