//! The ndarray boundary gives what the slice one gives, for contiguous and strided views.

use ndarray::{Array1, Array2};
use panhead_wavelet::{MorletCwt, Padding, ScaleBand};

#[test]
fn views_equal_slices() {
    let n = 2000;
    let dt = 1.0 / 400.0;
    let x: Vec<f64> = (0..n)
        .map(|i| (2.0 * std::f64::consts::PI * 12.0 * i as f64 * dt).sin())
        .collect();
    let mut cwt = MorletCwt::new(n, dt, &ScaleBand::default(), Padding::Minimal).unwrap();
    let power = cwt.power(&x).unwrap();
    let array = cwt.power_array(Array1::from(x.clone()).view()).unwrap();
    assert_eq!(array.dim(), (power.len(), n));
    for (row, p) in array.rows().into_iter().zip(&power) {
        assert_eq!(row.to_vec(), *p);
    }
    let sawp = cwt.sawp(&x).unwrap();
    // A strided input (every other column of a matrix) and a strided output.
    let mut m = Array2::<f64>::zeros((n, 2));
    m.column_mut(1).assign(&Array1::from(x));
    let mut out = Array2::<f64>::zeros((n, 3));
    cwt.sawp_view_inplace(m.column(1), out.column_mut(2))
        .unwrap();
    assert_eq!(out.column(2).to_vec(), sawp);
}
