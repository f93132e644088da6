//! Each strip's mass from its own accelerations (issue #30, item 5): a monitoring train's
//! wear figure, beside the stagger.
//!
//! A carbon strip loses mass as it wears while its carrier keeps the stiffness, so its
//! first bending mode rises as `f ∝ m^(−1/2)`. That mode is symmetric: it moves the right
//! and left sensors alike, in `a_r + a_l`, while the strip's roll (rigid, flat in
//! frequency above its 6.6 Hz resonance) fills `a_r − a_l`. Both are driven by the same
//! contact force, so the ratio of their power spectra cancels the force's spectrum (the
//! dropper-passing harmonics that make the raw spectra peak elsewhere) and peaks at the
//! bending mode. The mass factor against the model's strip is then
//! `(f_model / f_peak)²`, with `f_model` the model strip's first free bending mode: no
//! calibration on simulated data. Measured by `panhead validate strip-mass`
//! (`docs/robustness.md`).

use panhead_interaction_solver::RunOutput;
use panhead_pantograph::FlexiblePantograph;
use panhead_sensor::SensorModel;
use panhead_wavelet::welch;
use serde::{Deserialize, Serialize};

use crate::error::DatasetError;
use crate::gain_reference::balance_samples;
use crate::process::{Processor, RunWindows};
use crate::setup::StudySetup;

/// Length of the Welch segments (s), rounded up to a power of two of samples: about
/// 1 Hz bins, refined between bins by a parabola through the log ratio.
pub const MASS_SEGMENT_S: f64 = 1.0;

/// Half-width of the parabola's fit about the best bin, relative to its frequency
/// (±3 Hz at the default strip's 46.4 Hz, about the width of the mode in contact).
pub const PEAK_FIT_WIDTH: f64 = 0.065;

/// The fewest segments a signal must hold for an estimate (about 2.5 s).
pub const MASS_MIN_SEGMENTS: usize = 4;

/// The search for the peak covers mass factors `1/MASS_RANGE` to `MASS_RANGE`.
pub const MASS_RANGE: f64 = 2.0;

/// One strip's estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StripMass {
    /// Frequency of the first bending mode as the strip ran (Hz).
    pub peak_hz: f64,
    /// Mass against the model's strip, `(reference_hz / peak_hz)²`.
    pub factor: f64,
    /// `factor` times the model's strip mass (kg).
    pub mass_kg: f64,
}

/// Both strips' estimates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StripMassEstimate {
    /// The model strip's first free bending mode (Hz).
    pub reference_hz: f64,
    /// The model strip's mass (kg).
    pub nominal_kg: f64,
    /// The leading strip.
    pub leading: StripMass,
    /// The trailing strip.
    pub trailing: StripMass,
    /// The mean of the two factors (the strips of a run scale together in the scenarios).
    pub factor: f64,
}

/// The frequency (Hz) in `band` where the power of `right + left` over that of
/// `right − left` peaks (Welch segments of about [`MASS_SEGMENT_S`]), refined by a least-squares
/// parabola through the logarithm of the ratio within [`PEAK_FIT_WIDTH`] of the best bin. An error when
/// the signals are too short or too coarsely sampled for `band`, or when the ratio peaks
/// at the band's edge (no mode inside it).
pub fn symmetric_peak_hz(
    right: &[f64],
    left: &[f64],
    dt: f64,
    band: (f64, f64),
) -> Result<f64, DatasetError> {
    if right.len() != left.len() {
        return Err(DatasetError::StripMass(format!(
            "the right and left signals have {} and {} samples",
            right.len(),
            left.len()
        )));
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(invalid("dt", dt, "> 0 s"));
    }
    if !(0.0 < band.0 && band.0 < band.1 && band.1 < 0.5 / dt) {
        return Err(invalid(
            "band",
            band.1,
            &format!(
                "an interval from above 0 to below the Nyquist frequency {:.1} Hz",
                0.5 / dt
            ),
        ));
    }
    let segment = ((MASS_SEGMENT_S / dt).ceil() as usize).next_power_of_two();
    let needed = segment / 2 * (MASS_MIN_SEGMENTS + 1);
    if right.len() < needed {
        return Err(invalid(
            "signal length",
            right.len() as f64 * dt,
            &format!(
                "at least {:.2} s for a strip-mass estimate",
                needed as f64 * dt
            ),
        ));
    }
    let sum: Vec<f64> = right.iter().zip(left).map(|(r, l)| r + l).collect();
    let diff: Vec<f64> = right.iter().zip(left).map(|(r, l)| r - l).collect();
    let (s, d) = (welch(&sum, dt, segment)?, welch(&diff, dt, segment)?);
    let bins: Vec<usize> = (0..s.frequency.len())
        .filter(|&k| s.frequency[k] >= band.0 && s.frequency[k] <= band.1)
        .collect();
    let log_ratio = |k: usize| (s.density[k] / d.density[k]).log10();
    let mut best: Option<(usize, f64)> = None;
    for &k in &bins {
        let v = log_ratio(k);
        if v.is_finite() && best.map_or(true, |(_, b)| v > b) {
            best = Some((k, v));
        }
    }
    let (k, _) = best.ok_or_else(|| {
        DatasetError::StripMass(format!(
            "no strip motion to read between {:.1} and {:.1} Hz",
            band.0, band.1
        ))
    })?;
    if k == bins[0] || k == bins[bins.len() - 1] {
        return Err(DatasetError::StripMass(format!(
            "the strip's symmetric motion peaks at the edge of {:.1}-{:.1} Hz: its first \
             bending mode lies outside the mass range searched",
            band.0, band.1
        )));
    }
    // A least-squares parabola through the log ratio near the best bin: the mode in
    // contact is broad and the force's harmonics leave ripples on it, which three bins
    // alone follow.
    let half = PEAK_FIT_WIDTH * s.frequency[k];
    let near: Vec<(f64, f64)> = bins
        .iter()
        .filter(|&&j| (s.frequency[j] - s.frequency[k]).abs() <= half)
        .map(|&j| (s.frequency[j] - s.frequency[k], log_ratio(j)))
        .filter(|(_, v)| v.is_finite())
        .collect();
    Ok(s.frequency[k]
        + parabola_vertex(&near)
            .filter(|v| v.abs() <= half)
            .unwrap_or(0.0))
}

/// The vertex of the least-squares parabola through `points`, when it opens downwards.
fn parabola_vertex(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 3 {
        return None;
    }
    // Normal equations of v = c0 + c1·x + c2·x², solved by Cramer's rule.
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for &(x, v) in points {
        let p = [1.0, x, x * x];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += p[i] * p[j];
            }
            r[i] += p[i] * v;
        }
    }
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&m);
    let solve = |col: usize| {
        let mut a = m;
        for i in 0..3 {
            a[i][col] = r[i];
        }
        det(&a) / d
    };
    let (c1, c2) = (solve(1), solve(2));
    (d != 0.0 && c2 < 0.0).then(|| -c1 / (2.0 * c2))
}

/// Each strip's mass from its right and left accelerations (m/s², sampled every `dt` s),
/// leading strip first, against `pantograph`'s strip.
pub fn estimate_strip_mass(
    pantograph: &FlexiblePantograph,
    strips: [(&[f64], &[f64]); 2],
    dt: f64,
) -> Result<StripMassEstimate, DatasetError> {
    let strip = pantograph.strip();
    let reference_hz = strip.modes.first().map(|m| m.frequency_hz).ok_or_else(|| {
        DatasetError::StripMass(
            "the pantograph's strips have no flexible mode below their cutoff: \
             a strip-mass estimate needs the first bending mode"
                .into(),
        )
    })?;
    let band = (
        reference_hz / MASS_RANGE.sqrt(),
        reference_hz * MASS_RANGE.sqrt(),
    );
    let one = |(right, left): (&[f64], &[f64])| -> Result<StripMass, DatasetError> {
        let peak_hz = symmetric_peak_hz(right, left, dt, band)?;
        let factor = (reference_hz / peak_hz).powi(2);
        Ok(StripMass {
            peak_hz,
            factor,
            mass_kg: factor * strip.mass,
        })
    };
    let (leading, trailing) = (one(strips[0])?, one(strips[1])?);
    Ok(StripMassEstimate {
        reference_hz,
        nominal_kg: strip.mass,
        leading,
        trailing,
        factor: 0.5 * (leading.factor + trailing.factor),
    })
}

/// [`estimate_strip_mass`] with each strip's right/left gain offset (the gain reference's,
/// [`crate::gain_reference::offset`], leading strip first) divided out of its samples
/// first ([`balance_samples`]); `None` reads the samples as they are. Unmatched gains
/// leak `(g_r − g_l)/(g_r + g_l)` of the symmetric motion into `a_r − a_l`, which fills in
/// the ratio's peak.
pub fn estimate_strip_mass_balanced(
    pantograph: &FlexiblePantograph,
    strips: [(&[f64], &[f64]); 2],
    dt: f64,
    offsets: Option<[f64; 2]>,
) -> Result<StripMassEstimate, DatasetError> {
    let Some(offsets) = offsets else {
        return estimate_strip_mass(pantograph, strips, dt);
    };
    let [[lr, ll], [tr, tl]] =
        [0, 1].map(|s| balance_samples(offsets[s], strips[s].0, strips[s].1));
    estimate_strip_mass(pantograph, [(&lr, &ll), (&tr, &tl)], dt)
}

/// Both strips' masses in a simulated run `out` at `speed_kmh`, as its `sensors` record
/// them under `seed` ([`Processor::recorded_strips`]), balanced by the run's sensor gain
/// offsets ([`StudySetup::sensor_gain_offsets`] of its processed `windows`) when `setup`
/// has a gain reference: what `simulate`'s summary reports and Table 3's `strip_mass`
/// column holds.
pub fn recorded_strip_mass(
    setup: &StudySetup,
    out: &RunOutput,
    speed_kmh: f64,
    (sensors, seed): (&SensorModel, u64),
    windows: &RunWindows,
) -> Result<StripMassEstimate, DatasetError> {
    let (dt, strips) = Processor::new(setup.processing)?.recorded_strips(out, 0, sensors, seed)?;
    estimate_strip_mass_balanced(
        &FlexiblePantograph::new(&setup.pantograph)?,
        [
            (&strips[0].right, &strips[0].left),
            (&strips[1].right, &strips[1].left),
        ],
        dt,
        setup.sensor_gain_offsets(windows, speed_kmh),
    )
}

fn invalid(field: &str, value: f64, allowed: &str) -> DatasetError {
    DatasetError::InvalidParameter {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}
