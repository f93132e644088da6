//! Times the SAWP of a 110,800-sample signal (27.7 s at 4 kHz, 5–50 Hz, δj = 1/12),
//! plan included, `ROUNDS` times (argument 1, default 20); prints the median in
//! milliseconds. The Rust side of `scripts/bench_python_sawp.py`, which compares the
//! Python binding's time with it.
//!
//! `cargo run --release -p panhead-wavelet --example sawp_time -- 20`

use panhead_wavelet::{MorletCwt, Padding, ScaleBand};

/// What `panhead.sawp` does past its argument checks (one function, so that
/// `valgrind --tool=callgrind` can count it alone).
#[inline(never)]
fn plan_and_sawp(x: &[f64], dt: f64) -> Vec<f64> {
    let mut cwt =
        MorletCwt::new(x.len(), dt, &ScaleBand::default(), Padding::Minimal).expect("a valid plan");
    cwt.sawp(x).expect("a finite signal")
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20)
        .max(1);
    let (n, dt) = (110_800, 0.25e-3);
    // The same signal as the script's.
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            (std::f64::consts::TAU * 12.0 * t).sin()
                + 0.5 * (std::f64::consts::TAU * 37.0 * t).cos()
        })
        .collect();
    let mut ms: Vec<f64> = (0..rounds)
        .map(|_| {
            let t = std::time::Instant::now();
            std::hint::black_box(plan_and_sawp(&x, dt));
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    println!("{}", ms[rounds / 2]);
}
