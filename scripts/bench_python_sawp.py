"""The Python binding's overhead on `panhead.sawp` of 110,800 samples, as a ratio.

Interleaves PAIRS pairs (default 5) of: the Rust example `sawp_time` (plan and SAWP,
median of 20) and the same call from Python (median of 20), on the same signal; prints
each pair and the median ratio Python / Rust. The target (issue #31): within 5 %.

Run (with the wheel installed in this Python):
    cargo build --release -p panhead-wavelet --example sawp_time
    python scripts/bench_python_sawp.py [PAIRS]
    python scripts/bench_python_sawp.py --calls N
The second form only makes N calls (no timing, no Rust side): the Python half of the
instruction count, `valgrind --tool=callgrind python scripts/bench_python_sawp.py --calls 3`
against `valgrind --tool=callgrind target/release/examples/sawp_time 3`.
"""

import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import panhead

ROOT = pathlib.Path(__file__).resolve().parents[1]
RUST = ROOT / "target" / "release" / "examples" / "sawp_time"
N, DT, ROUNDS = 110_800, 0.25e-3, 20


def python_ms(x):
    times = []
    for _ in range(ROUNDS):
        t = time.perf_counter()
        panhead.sawp(x, DT)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def signal():
    t = np.arange(N) * DT
    return np.sin(2 * np.pi * 12.0 * t) + 0.5 * np.cos(2 * np.pi * 37.0 * t)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--calls":
        x = signal()
        for _ in range(int(sys.argv[2])):
            panhead.sawp(x, DT)
        return
    pairs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    if not RUST.is_file():
        sys.exit(f"{RUST} is missing: cargo build --release -p panhead-wavelet --example sawp_time")
    x = signal()
    ratios = []
    for k in range(pairs):
        rust = float(subprocess.run([str(RUST), str(ROUNDS)], capture_output=True, text=True,
                                    check=True).stdout)
        py = python_ms(x)
        ratios.append(py / rust)
        print(f"pair {k + 1}: Rust {rust:.2f} ms, Python {py:.2f} ms, ratio {py / rust:.3f}")
    print(f"median ratio Python / Rust: {statistics.median(ratios):.3f} over {pairs} pairs")


if __name__ == "__main__":
    main()
