//! Recording a signal through a [`SensorModel`]: planned once for a signal rate, then
//! applied to each sensor's signal.

use rand_distr::{Distribution, Normal};

use crate::butterworth::Butterworth;
use crate::error::SensorError;
use crate::model::{SensorDraw, SensorModel};

/// A [`SensorModel`] planned for signals sampled every `source_dt` seconds: the
/// anti-alias filter designed and the recorder's sampling interval fixed.
#[derive(Debug, Clone)]
pub struct Acquisition {
    model: SensorModel,
    source_dt: f64,
    output_dt: f64,
    filter: Option<Butterworth>,
}

/// Samples of the recorded signal for `n` source samples `source_dt` apart at
/// `output_dt`: every recorder tick inside the source's span.
fn ticks(n: usize, source_dt: f64, output_dt: f64) -> usize {
    if n == 0 || source_dt == output_dt {
        return n;
    }
    // A tick that lands on the last source sample up to rounding counts.
    ((n - 1) as f64 * source_dt / output_dt * (1.0 + 1e-12)).floor() as usize + 1
}

impl Acquisition {
    /// Plans `model` for signals at `1/source_dt` Hz; the sampling rate must not exceed
    /// it.
    pub fn new(model: &SensorModel, source_dt: f64) -> Result<Self, SensorError> {
        model.validate()?;
        panhead_check::min("source_dt", source_dt, 0.0, false)?;
        let source_hz = 1.0 / source_dt;
        let (output_dt, filter) = match model.sampling_hz {
            None => (source_dt, None),
            Some(fs) => {
                panhead_check::holds(
                    "sensors.sampling_hz",
                    fs,
                    fs <= source_hz * (1.0 + 1e-9),
                    &format!(
                        "in (0, {source_hz}] Hz: at most the simulated signal's rate \
                         (1/integration.dt)"
                    ),
                )?;
                let cutoff = model.anti_alias_cutoff * fs / 2.0;
                let filter = Butterworth::low_pass(model.anti_alias_order, cutoff, source_hz)?;
                (1.0 / fs, Some(filter))
            }
        };
        Ok(Self {
            model: *model,
            source_dt,
            output_dt,
            filter,
        })
    }

    /// The model.
    pub fn model(&self) -> &SensorModel {
        &self.model
    }

    /// The recorded signal's sampling interval (s).
    pub fn output_dt(&self) -> f64 {
        self.output_dt
    }

    /// Source samples per recorded sample: exactly 1 at the source's own rate, so that
    /// tick `k` falls on sample `k` bit for bit.
    fn ratio(&self) -> f64 {
        if self.model.sampling_hz.is_none() {
            1.0
        } else {
            self.output_dt / self.source_dt
        }
    }

    /// The number of recorded samples for `n` source samples.
    pub fn output_len(&self, n: usize) -> usize {
        ticks(n, self.source_dt, self.output_dt)
    }

    /// `x` (positions, times: anything known exactly) at the recorder's ticks, linear
    /// between source samples, with no sensor errors.
    pub fn resample(&self, x: &[f64]) -> Vec<f64> {
        let n = self.output_len(x.len());
        let ratio = self.ratio();
        (0..n).map(|k| interpolate(x, k as f64 * ratio)).collect()
    }

    /// Sensor `sensor`'s recording under `seed` of the acceleration `signal` (m/s², at
    /// `source_dt`), with the errors [`SensorModel::draw`] gives it.
    pub fn record(&self, signal: &[f64], seed: u64, sensor: u64) -> Result<Vec<f64>, SensorError> {
        if signal.len() < 2 {
            return Err(SensorError::TooShort(signal.len()));
        }
        if let Some((index, value)) = panhead_check::first_non_finite(signal) {
            return Err(SensorError::NonFinite { index, value });
        }
        let m = &self.model;
        let (draw, mut rng) = m.draw(seed, sensor);
        let SensorDraw {
            gain,
            bias,
            drift,
            delay_s,
        } = draw;
        let mut filtered = signal.to_vec();
        if let Some(f) = &self.filter {
            f.filter_inplace(&mut filtered);
        }
        let n = self.output_len(signal.len());
        let (ratio, shift) = (self.ratio(), delay_s / self.source_dt);
        let noise = Normal::new(0.0, m.noise_rms).expect("σ checked ≥ 0");
        let mut out = Vec::with_capacity(n);
        let mut clipped = 0usize;
        for k in 0..n {
            let t = k as f64 * self.output_dt;
            let a = interpolate(&filtered, k as f64 * ratio - shift);
            let mut v = gain * a + bias + drift * t;
            if m.noise_rms > 0.0 {
                v += noise.sample(&mut rng);
            }
            if let Some(range) = m.range_m_s2 {
                if v.abs() >= range {
                    clipped += 1;
                }
                v = v.clamp(-range, range);
                if let Some(bits) = m.bits {
                    v = quantize(v, range, bits);
                }
            }
            out.push(v);
        }
        if let Some(range) = m.range_m_s2 {
            if 2 * clipped >= n {
                return Err(SensorError::Clipped {
                    sensor,
                    range,
                    clipped,
                    samples: n,
                });
            }
        }
        Ok(out)
    }
}

/// `x` at fractional index `pos`, linear, held at the ends.
fn interpolate(x: &[f64], pos: f64) -> f64 {
    let last = x.len() - 1;
    if !(pos > 0.0) {
        return x[0];
    }
    if pos >= last as f64 {
        return x[last];
    }
    let i = pos.floor() as usize;
    let frac = pos - i as f64;
    if frac == 0.0 {
        x[i]
    } else {
        x[i] + frac * (x[i + 1] - x[i])
    }
}

/// `v` (within ±range) to the nearest of the `2^bits` levels of a two's-complement ADC
/// over ±range: steps of `2·range/2^bits`, from `−range` to `range − step`.
fn quantize(v: f64, range: f64, bits: u32) -> f64 {
    let levels = 2f64.powi(bits as i32);
    let step = 2.0 * range / levels;
    let code = (v / step).round().clamp(-levels / 2.0, levels / 2.0 - 1.0);
    code * step
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ideal_sensor_is_the_identity() {
        let x: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.37).sin() * 3.0).collect();
        let acq = Acquisition::new(&SensorModel::default(), 0.25e-3).unwrap();
        assert!(acq.model().is_ideal());
        assert_eq!(acq.record(&x, 1, 0).unwrap(), x);
        assert_eq!(acq.resample(&x), x);
    }

    #[test]
    fn quantization_rounds_to_the_adc_levels() {
        // 3 bits over ±4: steps of 1, codes −4..=3.
        assert_eq!(quantize(0.4, 4.0, 3), 0.0);
        assert_eq!(quantize(0.6, 4.0, 3), 1.0);
        assert_eq!(quantize(3.9, 4.0, 3), 3.0);
        assert_eq!(quantize(-4.0, 4.0, 3), -4.0);
        assert_eq!(ticks(5, 1.0, 2.0), 3);
        assert_eq!(ticks(4, 1.0, 2.0), 2);
        assert_eq!(ticks(1, 1.0, 2.0), 1);
        // 0.1 ms to 0.2 ms: the last tick lands on the last sample despite rounding.
        assert_eq!(ticks(10001, 1e-4, 2e-4), 5001);
    }
}
