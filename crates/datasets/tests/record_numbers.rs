//! A run's record is read back to make the dataset's tables: every number must parse to
//! the bits that were written. serde_json's default float parser can miss by an ulp;
//! its `float_roundtrip` feature (set in the workspace's Cargo.toml) cannot. Without it,
//! a program that used this crate without `panhead-ml` (which happened to turn it on)
//! wrote tables an ulp off its records: the Python wheel did, until this test.

use rand::{Rng, SeedableRng};

#[test]
fn record_numbers_read_back_to_the_bits_written() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    // The value that first showed it, then a spread of magnitudes.
    let mut values = vec![-1.048_299_135_082_167_3_f64, 0.1, 1e-300, 5e-324, f64::MAX];
    values.extend((0..20_000).map(|_| {
        let m: f64 = rng.gen_range(-1.0..1.0);
        m * 10f64.powi(rng.gen_range(-12..12))
    }));
    for v in values {
        let text = serde_json::to_string(&v).unwrap();
        let back: f64 = serde_json::from_str(&text).unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{text}");
    }
}
