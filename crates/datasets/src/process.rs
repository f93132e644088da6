//! From a run's strip accelerations to windowed SAWP and `Rt_stag` (paper §3.2): SAWP in
//! time over the band, then moving windows in distance over each strip's own positions,
//! on one window grid for all strips (index `k` is one place on the line).

use panhead_features::StripSignals;
use panhead_interaction_solver::{RunOutput, SensorTrace};
use panhead_wavelet::{MorletCwt, MovingWindow, Padding, ScaleBand, Windowed};
use serde::{Deserialize, Serialize};

use crate::error::DatasetError;
use crate::gain_reference::{self, GainReference};
use crate::recording::Recording;
use panhead_sensor::{Acquisition, SensorModel};

/// The signal processing: SAWP over [`DEFAULT_BAND`] (the paper's rule on this
/// project's strip; the paper's own numbers are 5–50 Hz), the paper's 5 m windows at 75 %
/// overlap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Processing {
    /// The SAWP band.
    pub band: ScaleBand,
    /// The distance-domain windows.
    pub window: MovingWindow,
    /// Calibrate each strip's right/left gain ratio from its own signals in this band
    /// before the SAWP band's windows ([`crate::gain_reference`]); off by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain_reference: Option<GainReference>,
}

impl Processing {
    /// Checks the band, the windows and the gain reference.
    pub fn validate(&self) -> Result<(), DatasetError> {
        self.band.validate()?;
        self.window.validate()?;
        if let Some(g) = &self.gain_reference {
            g.validate()?;
        }
        Ok(())
    }
}

impl Default for Processing {
    fn default() -> Self {
        Self {
            band: DEFAULT_BAND,
            window: MovingWindow::default(),
            gain_reference: None,
        }
    }
}

/// How far the SAWP band's edges keep from the strip's roll mode and its first flexible
/// mode, in standard deviations of a Morlet scale's frequency window (scale `s` responds
/// to angular frequency ω as `exp(−(sω − ω₀)²/2)`: a Gaussian of σ = 1/s about ω₀/s).
pub const BAND_CLEARANCE: f64 = 2.0;

/// The default SAWP band, 10.0–35.3 Hz with δj = 1/12:
/// [`interference_band`] of the default pantograph (roll 6.58 Hz, first flexible mode
/// 46.4 Hz) at [`BAND_CLEARANCE`], to 0.1 Hz.
///
/// The paper takes 5–50 Hz because there its strip's response is governed by the
/// interference of heave and roll, "above the rigid vibration modes" and below the
/// flexible ones ("above 50 Hz, flexible modes of the contact strips become dominant",
/// §3.3, Fig. 12b). On this project's strip (Table 1's sections) the first flexible mode
/// lies at 46.4 Hz, inside 5–50 Hz, and at speed it turns the installation's vertical
/// randomness into `Rt_stag` scatter (Fig. 17, `docs/lateral-signal.md`); the band here
/// follows the paper's rule rather than its numbers.
pub const DEFAULT_BAND: ScaleBand = ScaleBand {
    fmin: 10.0,
    fmax: 35.3,
    dj: 1.0 / 12.0,
};

/// The band where `pantograph`'s strips respond by the interference of their rigid heave
/// and roll (paper §3.3): every scale at least `clearance` σ of its own frequency window
/// above the roll mode on the attachments and below the strip's first flexible mode. In
/// the band's Fourier frequencies (`f = 1/(λ·s)`, [`panhead_wavelet::morlet::fourier_factor`]),
/// `2π·f_roll / (λ·(ω₀ − c))` to `2π·f_flex / (λ·(ω₀ + c))`; scales `dj` apart (octaves).
pub fn interference_band(
    pantograph: &panhead_pantograph::FlexiblePantograph,
    clearance: f64,
    dj: f64,
) -> Result<ScaleBand, DatasetError> {
    let w0 = panhead_wavelet::morlet::OMEGA0;
    if !(clearance >= 0.0 && clearance < w0) {
        return Err(DatasetError::InvalidParameter {
            field: "clearance".into(),
            value: clearance,
            allowed: format!("in [0, {w0}) (Morlet ω₀)"),
        });
    }
    let [_, roll] = pantograph.rigid_strip_frequencies();
    let flex = pantograph
        .strip()
        .modes
        .first()
        .map_or(f64::INFINITY, |m| m.frequency_hz);
    let lambda = panhead_wavelet::morlet::fourier_factor();
    let tau = std::f64::consts::TAU;
    let band = ScaleBand {
        fmin: tau * roll / (lambda * (w0 - clearance)),
        fmax: tau * flex / (lambda * (w0 + clearance)),
        dj,
    };
    if !band.fmax.is_finite() {
        return Err(DatasetError::InvalidParameter {
            field: "pantograph.cutoff_hz".into(),
            value: pantograph.config().cutoff_hz,
            allowed: "above the strip's first flexible mode (it bounds the band)".into(),
        });
    }
    band.validate()?;
    Ok(band)
}

pub use crate::recording::SENSOR_STREAM;

/// The strips of the flexible-strip pantograph, in the paper's order (Table 3: leading
/// first).
pub const STRIPS: [&str; 2] = ["leading", "trailing"];

/// Table 3's column names (leading strip first, as in the paper).
pub fn table3_names() -> Vec<String> {
    STRIPS
        .iter()
        .flat_map(|s| panhead_features::strip_feature_names(s))
        .collect()
}

/// One strip's signals: SAWP per sample and per window.
#[derive(Debug, Clone, PartialEq)]
pub struct StripTrace {
    /// Per-sample SAWP of the right (`+y`) sensor ((m/s²)²).
    pub sawp_right: Vec<f64>,
    /// Per-sample SAWP of the left (`−y`) sensor ((m/s²)²).
    pub sawp_left: Vec<f64>,
    /// The window means, named after the strip.
    pub windows: StripSignals,
    /// `Rt_stag` of each window.
    pub rt: Vec<f64>,
    /// The window means of the strip's heave acceleration, the mean of its right and left
    /// sensors' (m/s²): the vertical motion that the span's elasticity makes periodic, which
    /// places the line's supports ([`RunWindows::heave_peak`]).
    pub heave: Vec<f64>,
    /// The right/left gain offset divided out of the SAWP (log10 of the power ratio read
    /// in [`Processing::gain_reference`]'s band), or `None` without one.
    pub gain_offset: Option<f64>,
}

/// A run's processed signals: the window grid and each strip's SAWP and `Rt_stag`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunWindows {
    /// Window centres (m).
    pub centre: Vec<f64>,
    /// Window starts (m).
    pub start: Vec<f64>,
    /// The strips, in [`STRIPS`] order.
    pub strips: Vec<StripTrace>,
}

impl RunWindows {
    /// Where (m, in `(-span/2, span/2]`) the span-period component of the leading strip's
    /// heave acceleration peaks, on the window grid (`spacing` m apart;
    /// [`panhead_features::span_phase`]); `None` without one.
    pub fn heave_peak(&self, spacing: f64, span: f64) -> Option<f64> {
        let strip = self.strips.first()?;
        panhead_features::span_phase(&strip.heave, *self.centre.first()?, spacing, span)
    }

    /// The two strips' gain offsets ([`StripTrace::gain_offset`], in [`STRIPS`] order),
    /// when the processing read them.
    pub fn gain_offsets(&self) -> Option<[f64; 2]> {
        match self.strips.as_slice() {
            [a, b] => a.gain_offset.zip(b.gain_offset).map(|(a, b)| [a, b]),
            _ => None,
        }
    }

    /// The strip named `name`.
    pub fn strip(&self, name: &str) -> Option<&StripTrace> {
        self.strips.iter().find(|s| s.windows.name == name)
    }
}

/// One strip's signals as its sensors recorded them ([`Processor::recorded_strips`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedStrip {
    /// The strip's name (`leading`, `trailing`).
    pub name: &'static str,
    /// Its positions (m) at the recorder's ticks.
    pub x: Vec<f64>,
    /// The right (`+y`) sensor's acceleration (m/s²).
    pub right: Vec<f64>,
    /// The left (`−y`) sensor's acceleration (m/s²).
    pub left: Vec<f64>,
}

/// One strip's input to [`Processor::process_strips`].
#[derive(Debug, Clone, Copy)]
pub struct StripInput<'a> {
    /// The strip's name (`leading`, `trailing`).
    pub name: &'a str,
    /// Its position at each sample (m), increasing.
    pub x: &'a [f64],
    /// Acceleration of its right (`+y`) sensor (m/s²).
    pub right: &'a [f64],
    /// Acceleration of its left (`−y`) sensor (m/s²).
    pub left: &'a [f64],
}

/// Which of a run's sensor traces ([`SensorTrace::name`]) are each strip's right (`+y`)
/// and left (`−y`) sensor, in [`STRIPS`] order: `[right, left]` per strip. The default is
/// the flexible-strip pantograph's own names (`leading_right`, `leading_left`, ...).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SensorMap {
    /// The leading strip's `[right, left]` traces.
    pub leading: [String; 2],
    /// The trailing strip's `[right, left]` traces.
    pub trailing: [String; 2],
}

impl Default for SensorMap {
    fn default() -> Self {
        let names = |strip: &str| [format!("{strip}_right"), format!("{strip}_left")];
        Self {
            leading: names(STRIPS[0]),
            trailing: names(STRIPS[1]),
        }
    }
}

impl SensorMap {
    /// The strips' `[right, left]` traces in [`STRIPS`] order.
    pub fn strips(&self) -> [&[String; 2]; 2] {
        [&self.leading, &self.trailing]
    }
}

/// Processes runs; keeps the wavelet plan between runs of the same length (FFT plans and
/// buffers are made once).
pub struct Processor {
    processing: Processing,
    sensors: SensorMap,
    cwt: Option<(MorletCwt, f64)>,
    reference: Option<(MorletCwt, f64)>,
}

fn sensor<'a>(
    out: &'a RunOutput,
    pantograph: usize,
    name: &str,
) -> Result<&'a SensorTrace, DatasetError> {
    out.sensors
        .iter()
        .find(|s| s.pantograph == pantograph && s.name == name)
        .ok_or_else(|| DatasetError::MissingSensor(name.into()))
}

impl Processor {
    /// Checks the settings.
    pub fn new(processing: Processing) -> Result<Self, DatasetError> {
        processing.validate()?;
        Ok(Self {
            processing,
            sensors: SensorMap::default(),
            cwt: None,
            reference: None,
        })
    }

    /// The same, reading each strip's signals from the traces `sensors` names (four
    /// distinct, non-empty names).
    pub fn with_sensors(mut self, sensors: SensorMap) -> Result<Self, DatasetError> {
        let names: Vec<&String> = sensors.strips().into_iter().flatten().collect();
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() || names[..i].contains(n) {
                return Err(DatasetError::InvalidSensorMap(format!(
                    "trace name {n:?} is empty or given twice: four distinct names are needed"
                )));
            }
        }
        self.sensors = sensors;
        Ok(self)
    }

    /// The settings.
    pub fn processing(&self) -> &Processing {
        &self.processing
    }

    fn sawp(&mut self, x: &[f64], dt: f64) -> Result<Vec<f64>, DatasetError> {
        Ok(planned(&mut self.cwt, x.len(), dt, &self.processing.band)?.sawp(x)?)
    }

    /// The per-sample SAWP of `x` in the gain reference's band, `None` without one.
    fn reference_sawp(&mut self, x: &[f64], dt: f64) -> Result<Option<Vec<f64>>, DatasetError> {
        match self.processing.gain_reference {
            Some(g) => Ok(Some(
                planned(&mut self.reference, x.len(), dt, &g.band())?.sawp(x)?,
            )),
            None => Ok(None),
        }
    }

    /// SAWP, windows over `section` (m) and `Rt_stag` of both strips of pantograph
    /// `pantograph` of a run.
    pub fn process(
        &mut self,
        out: &RunOutput,
        pantograph: usize,
        section: (f64, f64),
    ) -> Result<RunWindows, DatasetError> {
        let strips = self
            .strip_traces(out, pantograph)?
            .map(|(name, right, left)| StripInput {
                name,
                x: &right.x,
                right: &right.acceleration,
                left: &left.acceleration,
            });
        self.process_strips(out.dt, &strips, section)
    }

    /// Each strip's name and its right and left traces in `out`, as the map names them.
    fn strip_traces<'a>(
        &self,
        out: &'a RunOutput,
        pantograph: usize,
    ) -> Result<[(&'static str, &'a SensorTrace, &'a SensorTrace); 2], DatasetError> {
        let [lead, trail] = self.sensors.strips();
        let pair = |[r, l]: &[String; 2]| -> Result<_, DatasetError> {
            Ok((sensor(out, pantograph, r)?, sensor(out, pantograph, l)?))
        };
        let ((lr, ll), (tr, tl)) = (pair(lead)?, pair(trail)?);
        Ok([(STRIPS[0], lr, ll), (STRIPS[1], tr, tl)])
    }

    /// [`Processor::process`] of the signals as `sensors` record them: each strip's right
    /// and left sensor with its own errors under `seed` (strip `s`'s right sensor is
    /// sensor [`SENSOR_STREAM`]` + 2s`, its left the next), the positions read at the
    /// recorder's ticks. The ideal model gives [`Processor::process`]'s result bit for bit.
    pub fn process_recorded(
        &mut self,
        out: &RunOutput,
        pantograph: usize,
        section: (f64, f64),
        sensors: &SensorModel,
        seed: u64,
    ) -> Result<RunWindows, DatasetError> {
        if sensors.is_ideal() {
            return self.process(out, pantograph, section);
        }
        let (dt, recorded) = self.recorded_strips(out, pantograph, sensors, seed)?;
        let strips: Vec<StripInput<'_>> = recorded
            .iter()
            .map(|r| StripInput {
                name: r.name,
                x: &r.x,
                right: &r.right,
                left: &r.left,
            })
            .collect();
        self.process_strips(dt, &strips, section)
    }

    /// Each strip's signals in `out` as `sensors` record them under `seed` (the rule of
    /// [`Processor::process_recorded`]), with the recorder's sampling interval (s).
    pub fn recorded_strips(
        &self,
        out: &RunOutput,
        pantograph: usize,
        sensors: &SensorModel,
        seed: u64,
    ) -> Result<(f64, Vec<RecordedStrip>), DatasetError> {
        let acq = Acquisition::new(sensors, out.dt)?;
        let mut recorded = Vec::with_capacity(STRIPS.len());
        for (s, (name, right, left)) in self.strip_traces(out, pantograph)?.into_iter().enumerate()
        {
            let id = SENSOR_STREAM + 2 * s as u64;
            recorded.push(RecordedStrip {
                name,
                x: acq.resample(&right.x),
                right: acq.record(&right.acceleration, seed, id)?,
                left: acq.record(&left.acceleration, seed, id + 1)?,
            });
        }
        Ok((acq.output_dt(), recorded))
    }

    /// The same for a recording, over each of `sections` (m): SAWP once over the whole
    /// recording, then each section's windows. Each strip's positions are the pantograph
    /// centre's shifted by half the strip spacing `strip_spacing` (m), the leading strip
    /// ahead; each section's [`StripTrace`] keeps the per-sample SAWP of the samples
    /// inside it.
    pub fn process_recording(
        &mut self,
        rec: &Recording,
        strip_spacing: f64,
        sections: &[(f64, f64)],
    ) -> Result<Vec<RunWindows>, DatasetError> {
        let half = strip_spacing / 2.0;
        let x: [Vec<f64>; 2] = [half, -half].map(|h| rec.x_m.iter().map(|x| x + h).collect());
        let sawp = [0, 1, 2, 3]
            .into_iter()
            .map(|k| self.sawp(&rec.acc[k], rec.dt))
            .collect::<Result<Vec<_>, _>>()?;
        let reference = [0, 1, 2, 3]
            .into_iter()
            .map(|k| self.reference_sawp(&rec.acc[k], rec.dt))
            .collect::<Result<Option<Vec<_>>, _>>()?;
        sections
            .iter()
            .map(|&section| {
                let strips = (0..2)
                    .map(|s| {
                        let (i0, i1) = (
                            x[s].partition_point(|&p| p < section.0),
                            x[s].partition_point(|&p| p < section.1),
                        );
                        self.window_strip(
                            STRIPS[s],
                            &x[s][i0..i1],
                            [&rec.acc[2 * s][i0..i1], &rec.acc[2 * s + 1][i0..i1]],
                            [
                                sawp[2 * s][i0..i1].to_vec(),
                                sawp[2 * s + 1][i0..i1].to_vec(),
                            ],
                            reference
                                .as_ref()
                                .map(|r| [&r[2 * s][i0..i1], &r[2 * s + 1][i0..i1]]),
                            section,
                        )
                    })
                    .collect::<Result<Vec<_>, DatasetError>>()?;
                Ok(on_one_grid(strips))
            })
            .collect()
    }

    /// SAWP in time at sampling interval `dt` (s), then windows over `section` (m) in
    /// each strip's own positions, on one grid for all strips, and `Rt_stag`.
    pub fn process_strips(
        &mut self,
        dt: f64,
        strips: &[StripInput<'_>],
        section: (f64, f64),
    ) -> Result<RunWindows, DatasetError> {
        let mut traces = Vec::with_capacity(strips.len());
        for strip in strips {
            let sawp = [self.sawp(strip.right, dt)?, self.sawp(strip.left, dt)?];
            let reference = self
                .reference_sawp(strip.right, dt)?
                .zip(self.reference_sawp(strip.left, dt)?);
            traces.push(
                self.window_strip(
                    strip.name,
                    strip.x,
                    [strip.right, strip.left],
                    sawp,
                    reference
                        .as_ref()
                        .map(|(r, l)| [r.as_slice(), l.as_slice()]),
                    section,
                )?,
            );
        }
        Ok(on_one_grid(traces))
    }

    /// One strip's trace over `section` from its per-sample SAWP `[right, left]` at
    /// positions `x`: the window means and `Rt_stag`, with the window grid (starts,
    /// centres); `acceleration` holds the right and left sensors' samples, for the heave;
    /// `reference` their per-sample SAWP in the gain reference's band, whose offset over
    /// `section` is divided out first.
    fn window_strip(
        &self,
        name: &str,
        x: &[f64],
        acceleration: [&[f64]; 2],
        [mut sawp_right, mut sawp_left]: [Vec<f64>; 2],
        reference: Option<[&[f64]; 2]>,
        section: (f64, f64),
    ) -> Result<(StripTrace, Windowed), DatasetError> {
        let window = self.processing.window;
        let gain_offset = match reference {
            Some([r, l]) => {
                let c = gain_reference::offset(&window, x, r, l, section)?;
                gain_reference::balance(c, &mut sawp_right, &mut sawp_left);
                Some(c)
            }
            None => None,
        };
        let mut right = window.apply(x, &sawp_right, section.0, section.1)?;
        let left = window.apply(x, &sawp_left, section.0, section.1)?;
        let windows = StripSignals {
            name: name.into(),
            sawp_right: std::mem::take(&mut right.mean),
            sawp_left: left.mean,
        };
        let rt = windows.rt_stag()?;
        let [r, l] = acceleration;
        let heave: Vec<f64> = r.iter().zip(l).map(|(r, l)| 0.5 * (r + l)).collect();
        let heave = window.apply(x, &heave, section.0, section.1)?.mean;
        let trace = StripTrace {
            sawp_right,
            sawp_left,
            windows,
            rt,
            heave,
            gain_offset,
        };
        Ok((trace, right))
    }
}

/// The plan in `slot`, made anew for a signal of `n` samples at `dt` (s) unless it is
/// that plan already (FFT plans and buffers are reused between runs of one length).
fn planned<'a>(
    slot: &'a mut Option<(MorletCwt, f64)>,
    n: usize,
    dt: f64,
    band: &ScaleBand,
) -> Result<&'a mut MorletCwt, DatasetError> {
    if !matches!(slot, Some((c, d)) if c.len() == n && *d == dt) {
        *slot = Some((MorletCwt::new(n, dt, band, Padding::Minimal)?, dt));
    }
    Ok(&mut slot.as_mut().expect("planned").0)
}

/// The strips' traces on their common window grid (the same section and windows give
/// every strip the same grid).
fn on_one_grid(strips: Vec<(StripTrace, Windowed)>) -> RunWindows {
    let mut grid = Windowed {
        start: Vec::new(),
        centre: Vec::new(),
        mean: Vec::new(),
    };
    let strips = strips
        .into_iter()
        .map(|(trace, g)| {
            grid = g;
            trace
        })
        .collect();
    RunWindows {
        centre: grid.centre,
        start: grid.start,
        strips,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use panhead_pantograph::{FlexibleConfig, FlexiblePantograph};
    use panhead_wavelet::morlet::{daughter_ft, fourier_factor};

    /// The wavelet's own response at angular frequency `omega`, relative to its peak, for
    /// the scale whose Fourier frequency is `f`.
    fn response(f: f64, omega: f64) -> f64 {
        let s = 1.0 / (fourier_factor() * f);
        let peak = panhead_wavelet::morlet::OMEGA0 / s;
        daughter_ft(s, omega, 1e-3) / daughter_ft(s, peak, 1e-3)
    }

    #[test]
    fn the_band_edges_keep_their_clearance_from_the_strip_modes() {
        let p = FlexiblePantograph::new(&FlexibleConfig::default()).unwrap();
        let band = interference_band(&p, BAND_CLEARANCE, 1.0 / 12.0).unwrap();
        let [_, roll] = p.rigid_strip_frequencies();
        let flex = p.strip().modes[0].frequency_hz;
        let tau = std::f64::consts::TAU;
        // Two σ: the edge scales see each mode at exp(−2) of their peak, and from the
        // far side of their peak (roll below the band, the flexible mode above).
        let c2 = (-0.5 * BAND_CLEARANCE * BAND_CLEARANCE).exp();
        assert!((response(band.fmin, tau * roll) - c2).abs() < 1e-12);
        assert!((response(band.fmax, tau * flex) - c2).abs() < 1e-12);
        assert!(band.fmin > roll && band.fmax < flex);
        // The default is that band to 0.1 Hz.
        assert!((DEFAULT_BAND.fmin - band.fmin).abs() <= 0.05, "{band:?}");
        assert!((DEFAULT_BAND.fmax - band.fmax).abs() <= 0.05, "{band:?}");
        assert_eq!(Processing::default().band, DEFAULT_BAND);
    }

    #[test]
    fn a_sensor_map_names_the_traces_to_read() {
        use panhead_interaction_solver::{RunOutput, SensorTrace};
        let dt = 1e-3;
        let trace = |name: &str, f: f64| {
            let mut t = SensorTrace::default();
            t.name = name.into();
            t.x = (0..4000).map(|i| 0.05 * i as f64).collect();
            t.acceleration = (0..4000)
                .map(|i| (std::f64::consts::TAU * f * i as f64 * dt).sin())
                .collect();
            t
        };
        let mut out = RunOutput::default();
        out.dt = dt;
        // The strips' traces under other names, the left sensors swapped on purpose.
        out.sensors = vec![
            trace("a", 20.0),
            trace("b", 25.0),
            trace("c", 30.0),
            trace("d", 15.0),
        ];
        let names = |r: &str, l: &str| [r.to_string(), l.to_string()];
        let map = SensorMap {
            leading: names("a", "b"),
            trailing: names("c", "d"),
        };
        let mut p = Processor::new(Processing::default())
            .unwrap()
            .with_sensors(map)
            .unwrap();
        let w = p.process(&out, 0, (20.0, 180.0)).unwrap();
        // Renamed, the traces give what they give under the default names.
        for (t, n) in out.sensors.iter_mut().zip([
            "leading_right",
            "leading_left",
            "trailing_right",
            "trailing_left",
        ]) {
            t.name = n.into();
        }
        let mut q = Processor::new(Processing::default()).unwrap();
        assert_eq!(w, q.process(&out, 0, (20.0, 180.0)).unwrap());
        // The default names are gone from a renamed run's view.
        let mut renamed = out.clone();
        renamed.sensors = vec![trace("a", 1.0)];
        let e = q.process(&renamed, 0, (20.0, 180.0));
        assert!(matches!(e, Err(DatasetError::MissingSensor(_))));
        let twice = SensorMap {
            leading: names("a", "a"),
            trailing: names("c", "d"),
        };
        assert!(Processor::new(Processing::default())
            .unwrap()
            .with_sensors(twice)
            .is_err());
    }

    #[test]
    fn a_strip_without_flexible_modes_gives_no_band() {
        let rigid = FlexibleConfig {
            cutoff_hz: 40.0,
            ..FlexibleConfig::default()
        };
        let p = FlexiblePantograph::new(&rigid).unwrap();
        let e = interference_band(&p, 2.0, 1.0 / 12.0).unwrap_err();
        assert!(e.to_string().contains("cutoff_hz"), "{e}");
        let p = FlexiblePantograph::new(&FlexibleConfig::default()).unwrap();
        let e = interference_band(&p, 6.0, 1.0 / 12.0).unwrap_err();
        assert!(e.to_string().contains("clearance"), "{e}");
    }
}
