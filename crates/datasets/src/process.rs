//! From a run's strip accelerations to windowed SAWP and `Rt_stag` (paper §3.2): SAWP in
//! time over the band, then moving windows in distance over each strip's own positions,
//! on one window grid for all strips (index `k` is one place on the line).

use panhead_features::StripSignals;
use panhead_interaction_solver::{RunOutput, SensorTrace};
use panhead_wavelet::{MorletCwt, MovingWindow, Padding, ScaleBand};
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

    /// The same for a recording: each strip's positions are the pantograph centre's
    /// shifted by half the strip spacing `strip_spacing` (m), the leading strip ahead.
    pub fn process_recording(
        &mut self,
        rec: &Recording,
        strip_spacing: f64,
        section: (f64, f64),
    ) -> Result<RunWindows, DatasetError> {
        let half = strip_spacing / 2.0;
        let lead: Vec<f64> = rec.x_m.iter().map(|x| x + half).collect();
        let trail: Vec<f64> = rec.x_m.iter().map(|x| x - half).collect();
        let strips = [
            StripInput {
                name: STRIPS[0],
                x: &lead,
                right: &rec.acc[0],
                left: &rec.acc[1],
            },
            StripInput {
                name: STRIPS[1],
                x: &trail,
                right: &rec.acc[2],
                left: &rec.acc[3],
            },
        ];
        self.process_strips(rec.dt, &strips, section)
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
        let (mut centre, mut start) = (Vec::new(), Vec::new());
        for strip in strips {
            let sawp_right = self.sawp(strip.right, dt)?;
            let sawp_left = self.sawp(strip.left, dt)?;
            let window = self.processing.window;
            let wr = window.apply(strip.x, &sawp_right, section.0, section.1)?;
            let wl = window.apply(strip.x, &sawp_left, section.0, section.1)?;
            let windows = StripSignals {
                name: strip.name.into(),
                sawp_right: wr.mean,
                sawp_left: wl.mean,
            };
            let rt = windows.rt_stag()?;
            centre = wr.centre;
            start = wr.start;
            traces.push(StripTrace {
                sawp_right,
                sawp_left,
                windows,
                rt,
            });
        }
        Ok(RunWindows {
            centre,
            start,
            strips: traces,
        })
    }
}
