//! Small synthetic tables shared by the tests.
#![allow(dead_code)]

use panhead_ml::{Dataset, Features, Task};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Friedman #1 with `extra` noise features: y = 10 sin(π x0 x1) + 20 (x2 − ½)² + 10 x3 + 5 x4 + ε.
pub fn friedman(rows: usize, extra: usize, noise: f64, seed: u64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cols = 5 + extra;
    let mut values = Vec::with_capacity(rows * cols);
    let mut y = Vec::with_capacity(rows);
    for _ in 0..rows {
        let x: Vec<f64> = (0..cols).map(|_| rng.gen::<f64>()).collect();
        let e: f64 = (0..12).map(|_| rng.gen::<f64>()).sum::<f64>() - 6.0;
        y.push(
            10.0 * (std::f64::consts::PI * x[0] * x[1]).sin()
                + 20.0 * (x[2] - 0.5).powi(2)
                + 10.0 * x[3]
                + 5.0 * x[4]
                + noise * e,
        );
        values.extend(x);
    }
    let names = (0..cols).map(|j| format!("f{j}")).collect();
    Dataset::new(
        Features::new(names, values).unwrap(),
        y,
        "y",
        Task::Regression,
    )
    .unwrap()
}

/// Imbalanced two-feature classes: class 1 (about `rate`) sits around (1.5, 1.5).
pub fn blobs(rows: usize, rate: f64, seed: u64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut values = Vec::with_capacity(rows * 3);
    let mut y = Vec::with_capacity(rows);
    for _ in 0..rows {
        let c = f64::from(u8::from(rng.gen::<f64>() < rate));
        let g = |rng: &mut ChaCha8Rng| (0..12).map(|_| rng.gen::<f64>()).sum::<f64>() - 6.0;
        values.extend([1.5 * c + g(&mut rng), 1.5 * c + g(&mut rng), g(&mut rng)]);
        y.push(c);
    }
    let names = vec!["a".into(), "b".into(), "noise".into()];
    Dataset::new(
        Features::new(names, values).unwrap(),
        y,
        "label",
        Task::Classification,
    )
    .unwrap()
}

/// Writes a dataset as CSV (target last); classification labels as healthy/faulty.
pub fn write_csv(data: &Dataset, path: &std::path::Path) {
    let mut s = data.x.names.join(",") + "," + &data.target + "\n";
    for i in 0..data.y.len() {
        let row: Vec<String> = data.x.row(i).iter().map(|v| format!("{v}")).collect();
        let t = match data.task {
            Task::Regression => format!("{}", data.y[i]),
            Task::Classification => (if data.y[i] == 1.0 {
                "faulty"
            } else {
                "healthy"
            })
            .into(),
        };
        s += &format!("{},{t}\n", row.join(","));
    }
    std::fs::write(path, s).unwrap();
}
