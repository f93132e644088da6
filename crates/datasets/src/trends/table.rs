//! The table `panhead validate stagger` prints, and what is known of the checks the
//! model fails (docs/pantograph.md, docs/lateral-signal.md).

use std::fmt;

use panhead_ocl_model::validation::verdict;

use super::checks::{StaggerReport, StaggerValidation, TrendCheck};

/// The report as `panhead validate stagger` prints it: the setup, every check beside the
/// paper's value and range, the series, Fig. 17's dispersion, the count of passing
/// checks and the known disagreement behind each failing figure.
pub struct StaggerTable<'a> {
    /// What was run.
    pub config: &'a StaggerValidation,
    /// Its results.
    pub report: &'a StaggerReport,
}

impl fmt::Display for StaggerTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (config, report) = (self.config, self.report);
        let p = &config.setup.pantograph;
        let processing = &config.setup.processing;
        writeln!(
            f,
            "Stagger trace against the paper's trends (Figs. 8, 10, 11, 13–15, 18b; §5.1.3)"
        )?;
        writeln!(
            f,
            "{} spans, flexible-strip pantograph (attachment damping c3 = {} N·s/m, modal damping {}), no randomness; SAWP {}–{} Hz, {} m windows at {:.0} % overlap; Figs. 10–11 at {} km/h, Figs. 13–15 at {} km/h\n",
            config.setup.line.catenary.geometry.spans,
            p.lumped.c3,
            p.modal_damping,
            processing.band.fmin,
            processing.band.fmax,
            processing.window.length,
            100.0 * processing.window.overlap,
            config.trace_speed,
            config.study_speed
        )?;
        writeln!(
            f,
            "{:<6} {:>6} {:<72} {:>8} {:>7} {:>17}  result",
            "figure", "km/h", "quantity", "value", "paper", "range"
        )?;
        for c in &report.checks {
            write_check(f, c)?;
        }
        writeln!(
            f,
            "\nThe parameter studies' series: mean |extreme| of Rt_stag (leading / trailing)"
        )?;
        for s in &report.series {
            let cells: Vec<String> = (0..s.values.len())
                .map(|i| {
                    format!(
                        "{}: {:.3} / {:.3}",
                        s.values[i], s.leading[i], s.trailing[i]
                    )
                })
                .collect();
            writeln!(
                f,
                "Fig. {} against {}: {}",
                s.figure,
                s.parameter,
                cells.join(", ")
            )?;
        }
        if !report.dispersion.is_empty() {
            writeln!(
                f,
                "\nFig. 17: std of Rt_stag across runs at the arms (leading / trailing)"
            )?;
            for c in &report.dispersion {
                writeln!(
                    f,
                    "{:>6} km/h, {:<8} randomness, {} runs: {:.3} / {:.3}",
                    c.speed_kmh,
                    format!("{:?}", c.randomness).to_lowercase(),
                    c.runs,
                    c.arm_std[0],
                    c.arm_std[1]
                )?;
            }
        }
        let passed = report.checks.iter().filter(|c| c.pass).count();
        write!(f, "\n{passed} of {} checks pass", report.checks.len())?;
        let mut noted = Vec::new();
        for c in report.checks.iter().filter(|c| !c.pass) {
            if let Some(note) = known_disagreement(&c.figure) {
                if !noted.contains(&note) {
                    write!(f, "\n\nFig./§ {}: {note}", c.figure)?;
                    noted.push(note);
                }
            }
        }
        Ok(())
    }
}

fn write_check(f: &mut fmt::Formatter<'_>, c: &TrendCheck) -> fmt::Result {
    let bound = |v: Option<f64>| v.map_or("–".into(), |v| format!("{v:.3}"));
    writeln!(
        f,
        "{:<6} {:>6} {:<72} {:>8.3} {:>7} {:>17}  {}",
        c.figure,
        c.speed_kmh,
        c.quantity,
        c.value,
        c.paper.map_or("–".into(), |p| format!("{p}")),
        format!("[{}, {}]", bound(c.min), bound(c.max)),
        verdict(c.pass)
    )
}

/// What is known of a check of `figure` that the model fails after an honest try.
pub fn known_disagreement(figure: &str) -> Option<&'static str> {
    match figure {
        "5.1.3" => Some(
            "at 40 km/h the strips' SAWP gathers where they pass the first droppers, 4.5 m \
             either side of each steady arm, and at the arm itself falls to a fraction of a per \
             cent of that, so Rt_stag there is a ratio of residues: each arm's extreme gets a \
             notch that splits it into two narrower ones, and the detection misses one arm; no attachment \
             or modal damping, steady-arm mass or stiffness removes it; the paper's detection \
             results are for 100-300 km/h, where every arm is found",
        ),
        "18b" => Some(
            "the levels of Rt_stag follow the SAWP band: with the default 10.0-35.3 Hz (the \
             paper's rule for the band on this strip, docs/lateral-signal.md) the mean maxima \
             are about a quarter (40 km/h) to a third (300 km/h) above those of the paper's \
             5-50 Hz, which met 1.05 and 0.8; their fall with speed holds",
        ),
        "17" => Some(
            "with both randomness the dispersion at 300 km/h is about that at 100 km/h (flat \
             within the 30 runs' sampling error) rather than slightly lower, and the vertical \
             randomness alone scatters Rt_stag about 1.6 times more at 300 than at 100 km/h \
             (3.7 times with the paper's band; docs/lateral-signal.md)",
        ),
        "13/15" => Some(
            "at 275 km/h the extremes are not monotonic in the strip mass: the leading strip's \
             dip between 2.55 and 3.9 kg and the trailing strip's fall at the top; on a finer \
             grid both grow over 2.55-4.55 kg at 250, 275 and 300 km/h but through a dip \
             whose place moves with the speed, an interplay of the strips' rigid modes with \
             the line's passing frequencies rather than a mass trend (docs/pantograph.md)",
        ),
        _ => None,
    }
}
