//! A recording cut into sections like the simulations' evaluated section, each with the
//! features the models were trained on: Table 3 per section, the steady arms detected on
//! its leading strip's `Rt_stag`, and their Table 4 rows once the stagger is estimated.

use panhead_features::{Extremum, SteadyArm};
use panhead_pantograph::FlexiblePantograph;

use crate::error::DatasetError;
use crate::line::LineConfig;
use crate::process::{Processor, RunWindows};
use crate::recording::Recording;
use crate::simulation::{detect_arms, table3_of, table4_rows, StudySetup};
use crate::strip_mass::{estimate_strip_mass_balanced, StripMassEstimate};

/// How much sooner than the lead-in a section aligned to a support may start (m).
pub const ALIGN_SLACK_M: f64 = 1.0;

/// Where a recording's sections lie, from the simulations' line: as long as their
/// evaluated section, starting as far into the recording as theirs starts into a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionLayout {
    /// Section length (m): the line's spans less one (paper: 13 × 55 m = 715 m).
    pub length_m: f64,
    /// Distance from the recording's first position to its first section (m): half a
    /// span less the run's start margin, so the start's transient stays outside.
    pub settle_m: f64,
    /// The span (m): with surveyed supports a section starts half a span past one.
    pub span_m: f64,
}

impl SectionLayout {
    /// The layout of `line`'s evaluated section.
    pub fn of(line: &LineConfig) -> Self {
        let g = &line.catenary.geometry;
        let span = g.span_length;
        Self {
            length_m: (g.spans as f64 - 1.0) * span,
            settle_m: span / 2.0 - line.margin,
            span_m: span,
        }
    }

    /// The sections `(from, to)` (m) of a pantograph whose centre runs from `first` to
    /// `last` (m) with strips `spacing` (m) apart, one after the other from `settle_m`
    /// past `first`; when `supports` (m) are known, from half a span past the first
    /// support that allows (up to [`ALIGN_SLACK_M`] sooner).
    pub fn sections(
        &self,
        first: f64,
        last: f64,
        spacing: f64,
        supports: &[f64],
    ) -> Vec<(f64, f64)> {
        // A line of one span has no section (and a zero length would never end the loop).
        if !(self.length_m > 0.0) {
            return Vec::new();
        }
        let earliest = first + self.settle_m.max(spacing / 2.0);
        // Aligned to a support, a section may start up to `ALIGN_SLACK_M` sooner (the
        // first sample of a run lies a step past its start).
        let aligned = first + (self.settle_m - ALIGN_SLACK_M).max(spacing / 2.0);
        let mut from = match supports
            .iter()
            .map(|s| s + self.span_m / 2.0)
            .find(|&s| s >= aligned)
        {
            Some(s) => s,
            None if supports.is_empty() => earliest,
            None => return Vec::new(),
        };
        // Both strips' windows must reach the section's end.
        let end = last - spacing / 2.0;
        let mut out = Vec::new();
        while from + self.length_m <= end + 1e-9 {
            out.push((from, from + self.length_m));
            from += self.length_m;
        }
        out
    }
}

/// One section of a recording and its features.
#[derive(Debug, Clone)]
pub struct RecordingSection {
    /// Start and end (m).
    pub range: (f64, f64),
    /// Mean speed over it (km/h).
    pub mean_speed_kmh: f64,
    /// The processed windows.
    pub windows: RunWindows,
    /// Table 3's features, in [`crate::table3_names_of`] the setup's order.
    pub table3: Vec<f64>,
    /// The steady arms detected on the leading strip.
    pub arms: Vec<SteadyArm>,
    /// How `Rt_stag` reads as a lateral position (the setup's
    /// `deviation_saturation_m`).
    pub saturation: Option<[f64; 2]>,
    /// Whether the reading fits an offset (the setup's `deviation_offset`).
    pub offset: bool,
    /// The setup's `deviation_calibration` at the section's mean speed, when set.
    pub fixed: Option<[[f64; 2]; 2]>,
}

impl RecordingSection {
    /// Table 4's rows of the detected arms for an estimated stagger (m). An arm's
    /// nominal lateral position is `st_ct + st_amp` at a peak of `Rt_stag` (the wire
    /// towards the right sensor) and `st_ct − st_amp` at a notch.
    pub fn arm_rows(&self, st_amp: f64, st_ct: f64) -> Result<Vec<Vec<f64>>, DatasetError> {
        let nominal: Vec<f64> = self
            .arms
            .iter()
            .map(|a| match a.kind {
                Extremum::Peak => st_ct + st_amp,
                Extremum::Notch => st_ct - st_amp,
            })
            .collect();
        table4_rows(
            &self.windows,
            &self.arms,
            st_amp,
            st_ct,
            &nominal,
            self.saturation,
            self.offset,
            self.fixed,
        )
    }
}

/// Each strip's sensor gain offset over a whole recording
/// ([`StudySetup::sensor_gain_offsets`] of each section at its mean speed, averaged: every
/// section reads the same sensors), `None` without a gain reference or without sections.
pub fn recording_gain_offsets(
    setup: &StudySetup,
    sections: &[RecordingSection],
) -> Option<[f64; 2]> {
    let each: Option<Vec<[f64; 2]>> = sections
        .iter()
        .map(|s| setup.sensor_gain_offsets(&s.windows, s.mean_speed_kmh))
        .collect();
    let each = each.filter(|e| !e.is_empty())?;
    let n = each.len() as f64;
    Some([0, 1].map(|k| each.iter().map(|o| o[k]).sum::<f64>() / n))
}

/// Processes `rec` section by section as `setup`'s simulations are processed (the same
/// SAWP band, windows, Table 3 settings and detection thresholds).
pub fn recording_sections(
    rec: &Recording,
    setup: &StudySetup,
    layout: &SectionLayout,
) -> Result<Vec<RecordingSection>, DatasetError> {
    setup.validate()?;
    if !(layout.length_m > 0.0) {
        return Err(DatasetError::InvalidParameter {
            field: "the models' line.catenary.geometry.spans".into(),
            value: layout.length_m / layout.span_m + 1.0,
            allowed: "at least 2: a section is the line's spans less one".into(),
        });
    }
    let spacing = setup.pantograph.strip_spacing;
    let ranges = layout.sections(rec.x_m[0], rec.x_m[rec.len() - 1], spacing, &rec.supports_m);
    if ranges.is_empty() {
        return Err(DatasetError::InvalidParameter {
            field: "recording length".into(),
            value: rec.x_m[rec.len() - 1] - rec.x_m[0],
            allowed: format!(
                "at least one section: {} m plus {} m of lead-in and half the strip spacing \
                 (the models' evaluated section)",
                layout.length_m, layout.settle_m
            ),
        });
    }
    let mut processor = Processor::new(setup.processing)?;
    let windows = processor.process_recording(rec, spacing, &ranges)?;
    let mut sections = ranges
        .into_iter()
        .zip(windows)
        .map(|(range, windows)| {
            let table3 = table3_of(&windows, setup)?;
            // A section has windows, so samples: its mean speed exists.
            let mean_speed_kmh =
                rec.mean_speed_kmh(range.0, range.1)
                    .ok_or(DatasetError::InvalidParameter {
                        field: "recording section".into(),
                        value: range.0,
                        allowed: "at least two samples in every section".into(),
                    })?;
            let arms = detect_arms(&windows, setup, mean_speed_kmh)?;
            Ok(RecordingSection {
                range,
                mean_speed_kmh,
                windows,
                table3,
                arms,
                saturation: setup.deviation_saturation_m,
                offset: setup.deviation_offset,
                fixed: setup.deviation_fixed(mean_speed_kmh),
            })
        })
        .collect::<Result<Vec<_>, DatasetError>>()?;
    if setup.reads_strip_mass() {
        // The strips weigh the same all along: the whole recording's estimate for every
        // section, as `infer` reports it.
        let mass = recording_strip_mass(rec, setup, &sections).map_err(|e| {
            DatasetError::StripMass(format!(
                "the setup's Table 3 reads the strip mass (table3_strip_mass or \
                 table3_mass_exponents), and this recording gives none: {e}"
            ))
        })?;
        for s in &mut sections {
            setup.scale_table3_by_mass(&mut s.table3, mass.factor, s.mean_speed_kmh)?;
            if setup.table3_strip_mass {
                s.table3.push(mass.factor);
            }
        }
    }
    Ok(sections)
}

/// Both strips' masses over the whole recording `rec`, its sensors balanced by
/// [`recording_gain_offsets`] of its `sections` when `setup` has a gain reference.
pub fn recording_strip_mass(
    rec: &Recording,
    setup: &StudySetup,
    sections: &[RecordingSection],
) -> Result<StripMassEstimate, DatasetError> {
    let [lr, ll, tr, tl] = &rec.acc;
    estimate_strip_mass_balanced(
        &FlexiblePantograph::new(&setup.pantograph)?,
        [(lr, ll), (tr, tl)],
        rec.dt,
        recording_gain_offsets(setup, sections),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_follow_the_simulated_line() {
        let layout = SectionLayout::of(&LineConfig::default());
        assert_eq!(layout.length_m, 715.0);
        assert_eq!(layout.settle_m, 22.5);
        // A simulated run: centre from 5 m to 770 − 5 − 0.3 m.
        let s = layout.sections(5.0, 764.7, 0.6, &[]);
        assert_eq!(s, vec![(27.5, 742.5)]);
        // Surveyed supports align the section half a span past one.
        let supports: Vec<f64> = (0..30).map(|k| 3.0 + 55.0 * k as f64).collect();
        let s = layout.sections(5.0, 1600.0, 0.6, &supports);
        assert_eq!(s, vec![(30.5, 745.5), (745.5, 1460.5)]);
        assert!(layout.sections(5.0, 500.0, 0.6, &[]).is_empty());
    }
}
