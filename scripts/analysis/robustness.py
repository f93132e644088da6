#!/usr/bin/env python3
"""The per-arm lateral signal under sensor errors: issue #28's Sc2 setup (disturbed_arms = 3,
seed 7, every case named alike so all draw the same stagger, faults and installation),
recorded through each `[sensors]` model below (and with the strip mass scattered); prints the rms and robust per-arm deviation
error, false detections per run and arms missed, as in docs/robustness.md.

Usage: python3 scripts/analysis/robustness.py [--offset] SPEED COUNT [CASE ...]
  --offset  reads Rt_stag with each run's fitted offset (`[setup] deviation_offset = true`)
The binary is $PANHEAD (default target/release/panhead); each case's folder goes under
$OUT/CASE (default robustness/); a rerun resumes the datasets already made.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rt_dispersion  # noqa: E402

REALISTIC = "[sensors]\nnoise_rms = 0.1\ngain_error = 0.05\nsampling_hz = 2000\nrange_m_s2 = 500\nbits = 16\n"
CASES = {
    "clean": "",
    "noise_0.01": "[sensors]\nnoise_rms = 0.01\n",
    "noise_0.1": "[sensors]\nnoise_rms = 0.1\n",
    "noise_1": "[sensors]\nnoise_rms = 1.0\n",
    "sampling_1k": "[sensors]\nsampling_hz = 1000\n",
    "sampling_2k": "[sensors]\nsampling_hz = 2000\n",
    "gain_5pc": "[sensors]\ngain_error = 0.05\n",
    "gain_20pc": "[sensors]\ngain_error = 0.2\n",
    "bias_drift": "[sensors]\nbias_rms = 0.5\ndrift_rms = 0.05\n",
    "offset_1ms": "[sensors]\ntime_offset_s = 0.001\n",
    "adc_16bit": "[sensors]\nrange_m_s2 = 500\nbits = 16\n",
    "realistic": REALISTIC,
    # Top-level keys go before any table.
    "mass_20pc": "strip_mass_scatter = 0.2\n",
    "mass_20pc_realistic": "strip_mass_scatter = 0.2\n" + REALISTIC,
    "asymmetry_20pc": "strip_asymmetry_scatter = 0.2\n",
    "asymmetry_50pc": "strip_asymmetry_scatter = 0.5\n",
}


def main(argv):
    offset = bool(argv) and argv[0] == "--offset"
    if offset:
        argv = argv[1:]
    if len(argv) < 2:
        sys.exit(__doc__)
    speed, count = argv[0], argv[1]
    names = argv[2:] or list(CASES)
    base = os.environ.get("OUT", "robustness")
    for name in names:
        rt_dispersion.OUT = os.path.join(base, name)
        extra = CASES[name]
        if offset:
            extra += "[setup]\ndeviation_offset = true\n"
        print(f"{name}:", end=" ", flush=True)
        rt_dispersion.arms(speed, count, "as_is", extra)


if __name__ == "__main__":
    main(sys.argv[1:])
