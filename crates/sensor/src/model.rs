//! What a sensor does to the acceleration it measures, as plain data (`[sensors]` in a
//! scenario file), and each sensor's seeded draw of its own errors.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::butterworth::MAX_ORDER;
use crate::error::SensorError;

/// An accelerometer and its acquisition chain. The default is the ideal sensor: the
/// signal as it is, at its own rate ([`SensorModel::is_ideal`]).
///
/// A sensor records `g·a(t − τ) + b + d·t` (gain `g`, delay `τ`, bias `b`, drift `d`, each
/// the sensor's own draw), through a Butterworth anti-alias filter, sampled at
/// `sampling_hz`, with white noise on each sample, clipped to ±`range_m_s2` and quantized to
/// `bits` over that full scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorModel {
    /// rms of the white noise on each recorded sample (m/s²), ≥ 0.
    pub noise_rms: f64,
    /// σ of each sensor's constant bias (m/s²), ≥ 0: `b ~ N(0, σ)`.
    pub bias_rms: f64,
    /// σ of each sensor's linear drift (m/s² per s), ≥ 0: `d ~ N(0, σ)`.
    pub drift_rms: f64,
    /// Largest relative gain error, in [0, 1): each sensor's gain `g ~ U(1 − e, 1 + e)`.
    pub gain_error: f64,
    /// Largest delay of a sensor against the recorder's clock (s), in [0, 1]: each
    /// sensor's `τ ~ U(−τmax, τmax)`.
    pub time_offset_s: f64,
    /// The recorder's sampling rate (Hz), at most the signal's own; absent: the signal's
    /// samples as they are, with no anti-alias filter.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampling_hz: Option<f64>,
    /// Order of the Butterworth anti-alias filter, 1..=12 (used with `sampling_hz`).
    pub anti_alias_order: usize,
    /// The anti-alias filter's −3 dB point as a fraction of the recorder's Nyquist
    /// frequency `sampling_hz / 2`, in (0, 1).
    pub anti_alias_cutoff: f64,
    /// Full scale (m/s²), > 0: samples beyond ±range are clipped; absent: no clipping.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_m_s2: Option<f64>,
    /// ADC resolution over the full scale (bits), 2..=32; needs `range_m_s2`; absent: no
    /// quantization.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bits: Option<u32>,
}

impl Default for SensorModel {
    fn default() -> Self {
        Self {
            noise_rms: 0.0,
            bias_rms: 0.0,
            drift_rms: 0.0,
            gain_error: 0.0,
            time_offset_s: 0.0,
            sampling_hz: None,
            anti_alias_order: 4,
            anti_alias_cutoff: 0.8,
            range_m_s2: None,
            bits: None,
        }
    }
}

/// One sensor's own errors, drawn from its seed ([`SensorModel::draw`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorDraw {
    /// Gain (1 for a perfect sensor).
    pub gain: f64,
    /// Constant bias (m/s²).
    pub bias: f64,
    /// Linear drift (m/s² per s).
    pub drift: f64,
    /// Delay against the recorder's clock (s).
    pub delay_s: f64,
}

fn field(name: &str) -> String {
    format!("sensors.{name}")
}

impl SensorModel {
    /// Whether the model leaves a signal exactly as it is.
    pub fn is_ideal(&self) -> bool {
        self.noise_rms == 0.0
            && self.bias_rms == 0.0
            && self.drift_rms == 0.0
            && self.gain_error == 0.0
            && self.time_offset_s == 0.0
            && self.sampling_hz.is_none()
            && self.range_m_s2.is_none()
            && self.bits.is_none()
    }

    /// Checks every field on its own; [`crate::Acquisition::new`] also checks the
    /// sampling rate against the signal's.
    pub fn validate(&self) -> Result<(), SensorError> {
        for (name, v) in [
            ("noise_rms", self.noise_rms),
            ("bias_rms", self.bias_rms),
            ("drift_rms", self.drift_rms),
        ] {
            panhead_check::min(&field(name), v, 0.0, true)?;
        }
        let e = self.gain_error;
        panhead_check::holds(
            &field("gain_error"),
            e,
            (0.0..1.0).contains(&e),
            "finite and in [0, 1) (a gain of 1 − e must stay above 0)",
        )?;
        panhead_check::range(&field("time_offset_s"), self.time_offset_s, 0.0, 1.0)?;
        if let Some(fs) = self.sampling_hz {
            panhead_check::min(&field("sampling_hz"), fs, 0.0, false)?;
        }
        let order = self.anti_alias_order;
        panhead_check::holds(
            &field("anti_alias_order"),
            order as f64,
            (1..=MAX_ORDER).contains(&order),
            &format!("an integer in 1..={MAX_ORDER}"),
        )?;
        let c = self.anti_alias_cutoff;
        panhead_check::holds(
            &field("anti_alias_cutoff"),
            c,
            c > 0.0 && c < 1.0,
            "finite and in (0, 1) (a fraction of the Nyquist frequency)",
        )?;
        if let Some(r) = self.range_m_s2 {
            panhead_check::min(&field("range_m_s2"), r, 0.0, false)?;
        }
        if let Some(bits) = self.bits {
            panhead_check::holds(
                &field("bits"),
                f64::from(bits),
                (2..=32).contains(&bits),
                "an integer in 2..=32",
            )?;
            panhead_check::holds(
                &field("bits"),
                f64::from(bits),
                self.range_m_s2.is_some(),
                "set together with sensors.range_m_s2 (the full scale it divides)",
            )?;
        }
        Ok(())
    }

    /// Sensor `sensor`'s errors under `seed`, with the random stream of its white noise
    /// after them: the same (seed, sensor) always gives the same sensor.
    pub fn draw(&self, seed: u64, sensor: u64) -> (SensorDraw, ChaCha8Rng) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(sensor);
        let unit = Normal::new(0.0, 1.0).expect("unit normal");
        let sym = |rng: &mut ChaCha8Rng| 2.0 * rng.gen::<f64>() - 1.0;
        // Every quantity is drawn whether or not it is used, so turning one error on
        // leaves the others' draws alone.
        let gain = 1.0 + self.gain_error * sym(&mut rng);
        let delay_s = self.time_offset_s * sym(&mut rng);
        let bias = self.bias_rms * unit.sample(&mut rng);
        let drift = self.drift_rms * unit.sample(&mut rng);
        (
            SensorDraw {
                gain,
                bias,
                drift,
                delay_s,
            },
            rng,
        )
    }
}
