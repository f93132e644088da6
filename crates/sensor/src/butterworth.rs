//! Butterworth low-pass filters as cascades of second-order sections, designed by the
//! bilinear transform with a pre-warped cutoff (the design of `scipy.signal.butter`), and
//! run in direct form II transposed from rest (as `scipy.signal.sosfilt` with no initial
//! state).

use crate::error::SensorError;

/// One second-order section `b0 + b1 z⁻¹ + b2 z⁻² over 1 + a1 z⁻¹ + a2 z⁻²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator `[b0, b1, b2]`.
    pub b: [f64; 3],
    /// Denominator `[a1, a2]` (`a0 = 1`).
    pub a: [f64; 2],
}

/// A digital Butterworth low-pass filter of order `order` with its −3 dB point at
/// `cutoff_hz`, for samples at `sample_hz`: ⌈order/2⌉ sections, each of unit gain at DC.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    sections: Vec<Biquad>,
}

/// The largest order accepted (higher orders gain nothing for an anti-alias filter and
/// lose accuracy in the pole pairs).
pub const MAX_ORDER: usize = 12;

impl Butterworth {
    /// Designs the filter; `order` in 1..=[`MAX_ORDER`], `0 < cutoff_hz < sample_hz / 2`.
    pub fn low_pass(order: usize, cutoff_hz: f64, sample_hz: f64) -> Result<Self, SensorError> {
        panhead_check::min("sample_hz", sample_hz, 0.0, false)?;
        panhead_check::holds(
            "order",
            order as f64,
            (1..=MAX_ORDER).contains(&order),
            &format!("an integer in 1..={MAX_ORDER}"),
        )?;
        panhead_check::holds(
            "cutoff_hz",
            cutoff_hz,
            cutoff_hz > 0.0 && cutoff_hz < sample_hz / 2.0,
            &format!(
                "in (0, {}) Hz (below the Nyquist frequency)",
                sample_hz / 2.0
            ),
        )?;
        // Pre-warped analog cutoff, as the bilinear transform's s = 2·fs·(z − 1)/(z + 1)
        // maps it back onto cutoff_hz.
        let fs2 = 2.0 * sample_hz;
        let wc = fs2 * (std::f64::consts::PI * cutoff_hz / sample_hz).tan();
        let n = order as f64;
        let mut sections = Vec::with_capacity(order.div_ceil(2));
        // Analog poles wc·e^{iθ} in the left half plane, θ = π(2k + n + 1)/(2n); the upper
        // ones (k < n/2) stand for their conjugate pairs.
        for k in 0..order / 2 {
            let theta = std::f64::consts::PI * (2.0 * k as f64 + n + 1.0) / (2.0 * n);
            let (ar, ai) = (wc * theta.cos() / fs2, wc * theta.sin() / fs2);
            // z = (1 + a) / (1 − a)
            let (nr, ni) = (1.0 + ar, ai);
            let (dr, di) = (1.0 - ar, -ai);
            let d = dr * dr + di * di;
            let (zr, zi) = ((nr * dr + ni * di) / d, (ni * dr - nr * di) / d);
            let (a1, a2) = (-2.0 * zr, zr * zr + zi * zi);
            // Both zeros at z = −1; unit gain at z = 1.
            let g = (1.0 + a1 + a2) / 4.0;
            sections.push(Biquad {
                b: [g, 2.0 * g, g],
                a: [a1, a2],
            });
        }
        if order % 2 == 1 {
            // The real pole at −wc.
            let a = -wc / fs2;
            let z = (1.0 + a) / (1.0 - a);
            let g = (1.0 - z) / 2.0;
            sections.push(Biquad {
                b: [g, g, 0.0],
                a: [-z, 0.0],
            });
        }
        Ok(Self { sections })
    }

    /// The sections, in the order they run.
    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// Filters `x` in place, from rest.
    pub fn filter_inplace(&self, x: &mut [f64]) {
        for s in &self.sections {
            let (mut w1, mut w2) = (0.0, 0.0);
            for v in x.iter_mut() {
                let y = s.b[0] * *v + w1;
                w1 = s.b[1] * *v - s.a[0] * y + w2;
                w2 = s.b[2] * *v - s.a[1] * y;
                *v = y;
            }
        }
    }

    /// The gain |H(e^{iω})| at frequency `f_hz` for samples at `sample_hz`.
    pub fn gain_at(&self, f_hz: f64, sample_hz: f64) -> f64 {
        let w = std::f64::consts::TAU * f_hz / sample_hz;
        let (c1, s1, c2, s2) = (w.cos(), -w.sin(), (2.0 * w).cos(), -(2.0 * w).sin());
        self.sections
            .iter()
            .map(|s| {
                let (nr, ni) = (
                    s.b[0] + s.b[1] * c1 + s.b[2] * c2,
                    s.b[1] * s1 + s.b[2] * s2,
                );
                let (dr, di) = (1.0 + s.a[0] * c1 + s.a[1] * c2, s.a[0] * s1 + s.a[1] * s2);
                ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt()
            })
            .product()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_magnitude_is_butterworths() {
        // |H| = 1/√(1 + (Ω/Ωc)^{2n}) in the pre-warped analog frequency Ω = tan(πf/fs).
        for order in 1..=MAX_ORDER {
            let (fc, fs) = (800.0, 4000.0);
            let f = Butterworth::low_pass(order, fc, fs).unwrap();
            for probe in [0.0, 100.0, 400.0, 800.0, 1200.0, 1900.0] {
                let w = (std::f64::consts::PI * probe / fs).tan()
                    / (std::f64::consts::PI * fc / fs).tan();
                let want = 1.0 / (1.0 + w.powi(2 * order as i32)).sqrt();
                let got = f.gain_at(probe, fs);
                assert!(
                    (got - want).abs() < 1e-10,
                    "order {order} at {probe} Hz: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn bad_designs_are_refused() {
        for (order, fc, fs, field) in [
            (0, 100.0, 1000.0, "order"),
            (13, 100.0, 1000.0, "order"),
            (4, 500.0, 1000.0, "cutoff_hz"),
            (4, 0.0, 1000.0, "cutoff_hz"),
            (4, f64::NAN, 1000.0, "cutoff_hz"),
            (4, 100.0, 0.0, "sample_hz"),
        ] {
            match Butterworth::low_pass(order, fc, fs) {
                Err(SensorError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{order} {fc} {fs}: {other:?}"),
            }
        }
    }
}
