//! The path GLM (`ModelSpec::GlmPath`, 10 inner folds × 100 strengths) on a table shaped
//! like `M_y`'s at the quick profile: 1,341 rows, 20 columns, some exactly collinear
//! (a centre, an amplitude and their sum, as `nominal_y_m = st_ct ± st_amp`) and some 0/1
//! flags, a noisy linear target; squared loss and log loss, lasso and an elastic net.

// criterion_group! generates undocumented items.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use panhead_ml::{ModelSpec, Task};
use rand::{Rng, SeedableRng};

fn table(rows: usize) -> (Vec<f64>, usize, Vec<f64>, Vec<f64>) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let cols = 20;
    let (mut x, mut y, mut labels) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..rows {
        let centre = rng.gen_range(-0.1..0.1);
        let amp = rng.gen_range(0.1..0.3);
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        let nominal = centre + sign * amp;
        let found = f64::from(rng.gen_bool(0.95));
        let mut row = vec![centre, amp, nominal, sign, found, 1.0 - found];
        while row.len() < cols {
            let v: f64 = rng.gen_range(-1.0..1.0);
            row.push(0.3 * nominal + 0.05 * v);
        }
        let deviation: f64 = rng.gen_range(-0.05..0.05);
        y.push(nominal + deviation + 0.3 * (row[6] - row[7]) + 0.01 * rng.gen_range(-1.0..1.0));
        labels.push(f64::from(deviation.abs() > 0.03));
        x.extend(row);
    }
    (x, cols, y, labels)
}

fn bench(c: &mut Criterion) {
    let (x, cols, y, labels) = table(1341);
    let mut group = c.benchmark_group("glm_path_1341x20");
    group.sample_size(10);
    for l1_ratio in [1.0, 0.5] {
        let spec = ModelSpec::GlmPath { l1_ratio };
        group.bench_function(format!("gaussian_l1_{l1_ratio}"), |b| {
            b.iter(|| spec.fit(Task::Regression, &x, cols, &y, 1).unwrap())
        });
        group.bench_function(format!("logistic_l1_{l1_ratio}"), |b| {
            b.iter(|| {
                spec.fit(Task::Classification, &x, cols, &labels, 1)
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
