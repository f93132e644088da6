//! # panhead-sensor
//!
//! What a real accelerometer and its recorder do to a signal, for panhead's signal path
//! between the simulated strip accelerations and the SAWP (and for testing a method on a
//! recording): white noise, a constant bias and a slow linear drift, a gain error and a
//! delay of each sensor against the recorder's clock, a Butterworth anti-alias filter and
//! resampling at the recorder's rate, clipping at full scale and quantization. The crate
//! knows nothing about mechanics: it takes samples and gives samples.
//!
//! **Conventions and units.** Accelerations in m/s², times in s, rates in Hz. A
//! [`SensorModel`] is plain data (`[sensors]` in a scenario file); its default is the ideal
//! sensor, which leaves a signal bit for bit as it is. Each sensor's own errors (gain,
//! bias, drift, delay) and its noise come from a seed and the sensor's index
//! ([`SensorModel::draw`]): the same pair always records the same signal the same way.
//!
//! **The chain**, for a signal `a` sampled every `source_dt`:
//! `g·a(t − τ) + b + d·t`, filtered by the anti-alias filter (order `anti_alias_order`, −3 dB
//! at `anti_alias_cutoff · sampling_hz / 2`, designed at the source rate by the bilinear
//! transform as `scipy.signal.butter` does, run from rest), read at the recorder's ticks
//! `t_k = k / sampling_hz` (linear between source samples), plus white noise of
//! `noise_rms`, clipped to ±`range_m_s2`, quantized to `bits` over that full scale. A
//! range that clips half the samples or more is an error ([`SensorError::Clipped`]).
//! The filter is causal, as an analog anti-alias filter is: it delays every sensor alike.
//!
//! ```
//! use panhead_sensor::{Acquisition, SensorModel};
//!
//! // A 20 Hz tone simulated at 10 kHz, recorded at 5 kHz by a noisy 16-bit sensor.
//! let dt = 1e-4;
//! let a: Vec<f64> = (0..10_000)
//!     .map(|i| 5.0 * (std::f64::consts::TAU * 20.0 * i as f64 * dt).sin())
//!     .collect();
//! let model = SensorModel {
//!     noise_rms: 0.1,
//!     gain_error: 0.05,
//!     sampling_hz: Some(5000.0),
//!     range_m_s2: Some(500.0),
//!     bits: Some(16),
//!     ..SensorModel::default()
//! };
//! let acq = Acquisition::new(&model, dt)?;
//! let right = acq.record(&a, 42, 0)?;
//! assert_eq!(right.len(), 5000);
//! assert_eq!(acq.output_dt(), 2e-4);
//! // The same seed and sensor record the same samples.
//! assert_eq!(right, acq.record(&a, 42, 0)?);
//! # Ok::<(), panhead_sensor::SensorError>(())
//! ```

#![cfg_attr(docsrs, feature(doc_auto_cfg))]

pub mod acquire;
pub mod butterworth;
pub mod error;
pub mod model;

pub use acquire::Acquisition;
pub use butterworth::{Biquad, Butterworth};
pub use error::SensorError;
pub use model::{SensorDraw, SensorModel};
