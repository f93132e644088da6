//! # panhead-features
//!
//! Features for stagger estimation and steady-arm diagnosis (paper Sections 5.1.2–5.1.3):
//! scipy-compatible peak prominence and width ([`peaks`](mod@peaks)), steady-arm detection from the
//! peaks and notches of `Rt_stag` ([`detect_steady_arms`]), the 36 features of Table 3
//! ([`table3()`]) and the 8 of Table 4 ([`table4()`]), and a CSV [`FeatureTable`]. Nothing here
//! knows about mechanics: inputs are windowed SAWP signals on a common grid.
//!
//! ## Conventions
//! - Signals are window values on one grid (by default 5 m windows every 1.25 m); index
//!   `k` is the same place for every strip and sensor.
//! - `Rt_stag = log10(SAWP_right/SAWP_left)`, right being `+y`.
//! - Standard deviations are population ones (ddof = 0, NumPy's default).
//! - PSD: the periodogram of the window values (mean removed), wavelength in metres;
//!   "dominant peaks" are the two largest local maxima of the density.
//! - Relative extrema of `Rt_stag` (features 7–8): local maxima (of `Rt` or `−Rt`) with
//!   prominence ≥ 0.2; their `Rt` values are averaged; with none, the mean of `Rt`.
//! - Steady arms: every peak and notch of `Rt_stag` past the thresholds (the paper's
//!   rule), or, with [`DetectionConfig::span`], at most one per span on a comb fitted to
//!   the detections ([`one_per_span`], [`comb_phase`]) and an arm `placed` at each tooth
//!   inside the signal that kept none. With [`DetectionConfig::teeth`] the comb is known
//!   beforehand (e.g. [`span_phase`] of a signal tied to the supports) and every tooth gets
//!   an arm, however weak the stagger.
//!
//! ## Example
//! ```
//! use panhead_features::{detect_steady_arms, DetectionConfig};
//!
//! # fn main() -> Result<(), panhead_features::FeatureError> {
//! // Rt_stag of a zig-zag: peaks every 110 m, notches in between, windows every 1.25 m.
//! let rt: Vec<f64> = (0..616)
//!     .map(|k| 0.5 * (std::f64::consts::TAU * k as f64 * 1.25 / 110.0).cos())
//!     .collect();
//! let arms = detect_steady_arms(&rt, 2.5, &DetectionConfig::default())?;
//! assert!(arms.len() >= 12);
//! assert!((arms[1].position - arms[0].position - 55.0).abs() < 1.3);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

mod error;
pub mod peaks;
pub mod steady_arm;
pub mod strip;
pub mod table;
pub mod table3;
pub mod table4;

pub use error::FeatureError;
pub use peaks::{find_peaks, local_maxima, Peak};
pub use steady_arm::{
    comb_phase, detect_steady_arms, match_arms, one_per_span, span_phase, DetectionConfig,
    Extremum, SteadyArm, COMB_MIN_DETECTIONS,
};
pub use strip::StripSignals;
pub use table::FeatureTable;
pub use table3::{strip_feature_names, strip_features, table3, Table3Config};
pub use table4::{
    check_saturation, fit_saturation, table4, table4_deviation, table4_deviation_calibrated,
    table4_deviation_fixed, table4_deviation_names, table4_names,
};
