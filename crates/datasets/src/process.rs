//! From a run's strip accelerations to windowed SAWP and `Rt_stag` (paper §3.2): SAWP in
//! time over the band, then moving windows in distance over each strip's own positions,
//! on one window grid for all strips (index `k` is one place on the line).

use panhead_features::StripSignals;
use panhead_interaction_solver::{RunOutput, SensorTrace};
use panhead_wavelet::{MorletCwt, MovingWindow, Padding, ScaleBand, Windowed};
use serde::{Deserialize, Serialize};

use crate::error::DatasetError;
use crate::recording::Recording;

/// The signal processing of the paper: SAWP over 5–50 Hz, 5 m windows at 75 % overlap.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Processing {
    /// The SAWP band.
    pub band: ScaleBand,
    /// The distance-domain windows.
    pub window: MovingWindow,
}

/// The strips of the flexible-strip pantograph, in the paper's order (Table 3: leading
/// first).
pub const STRIPS: [&str; 2] = ["leading", "trailing"];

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
    /// The strip named `name`.
    pub fn strip(&self, name: &str) -> Option<&StripTrace> {
        self.strips.iter().find(|s| s.windows.name == name)
    }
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

/// Processes runs; keeps the wavelet plan between runs of the same length (FFT plans and
/// buffers are made once).
pub struct Processor {
    processing: Processing,
    cwt: Option<MorletCwt>,
    dt: f64,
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
        processing.band.validate()?;
        processing.window.validate()?;
        Ok(Self {
            processing,
            cwt: None,
            dt: 0.0,
        })
    }

    /// The settings.
    pub fn processing(&self) -> &Processing {
        &self.processing
    }

    fn sawp(&mut self, x: &[f64], dt: f64) -> Result<Vec<f64>, DatasetError> {
        let stale = match &self.cwt {
            Some(c) => c.len() != x.len() || self.dt != dt,
            None => true,
        };
        if stale {
            self.cwt = Some(MorletCwt::new(
                x.len(),
                dt,
                &self.processing.band,
                Padding::Minimal,
            )?);
            self.dt = dt;
        }
        Ok(self.cwt.as_mut().expect("planned").sawp(x)?)
    }

    /// SAWP, windows over `section` (m) and `Rt_stag` of both strips of pantograph
    /// `pantograph` of a run.
    pub fn process(
        &mut self,
        out: &RunOutput,
        pantograph: usize,
        section: (f64, f64),
    ) -> Result<RunWindows, DatasetError> {
        let mut strips = Vec::with_capacity(STRIPS.len());
        for name in STRIPS {
            let right = sensor(out, pantograph, &format!("{name}_right"))?;
            let left = sensor(out, pantograph, &format!("{name}_left"))?;
            strips.push(StripInput {
                name,
                x: &right.x,
                right: &right.acceleration,
                left: &left.acceleration,
            });
        }
        self.process_strips(out.dt, &strips, section)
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
                            sawp[2 * s][i0..i1].to_vec(),
                            sawp[2 * s + 1][i0..i1].to_vec(),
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
            let sawp_right = self.sawp(strip.right, dt)?;
            let sawp_left = self.sawp(strip.left, dt)?;
            traces.push(self.window_strip(strip.name, strip.x, sawp_right, sawp_left, section)?);
        }
        Ok(on_one_grid(traces))
    }

    /// One strip's trace over `section` from its per-sample SAWP at positions `x`: the
    /// window means and `Rt_stag`, with the window grid (starts, centres).
    fn window_strip(
        &self,
        name: &str,
        x: &[f64],
        sawp_right: Vec<f64>,
        sawp_left: Vec<f64>,
        section: (f64, f64),
    ) -> Result<(StripTrace, Windowed), DatasetError> {
        let window = self.processing.window;
        let mut right = window.apply(x, &sawp_right, section.0, section.1)?;
        let left = window.apply(x, &sawp_left, section.0, section.1)?;
        let windows = StripSignals {
            name: name.into(),
            sawp_right: std::mem::take(&mut right.mean),
            sawp_left: left.mean,
        };
        let rt = windows.rt_stag()?;
        let trace = StripTrace {
            sawp_right,
            sawp_left,
            windows,
            rt,
        };
        Ok((trace, right))
    }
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
