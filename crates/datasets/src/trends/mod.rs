//! The paper's trend figures as checks (`panhead validate stagger`): `Rt_stag` follows
//! the wire's lateral position at every speed (Fig. 8), its extremes grow with the stagger
//! amplitude (Fig. 11), lean to the near side for an offset centre (Figs. 10–11), grow
//! with the strip mass (Figs. 13, 15), barely change with the attachment stiffness
//! (Fig. 14) and fall slowly with speed (Fig. 18b); steady-arm detection finds every arm
//! (§5.1.3).
//!
//! Measures of one run, over the line's section ([`Line::section`](crate::Line::section)):
//! - the correlation of `Rt_stag` with the wire's lateral position at the window centres;
//! - the mean of the relative maxima (minima): at each steady arm that registers the wire
//!   to the right (left) of the stagger centre, the largest (smallest) `Rt_stag` within a
//!   quarter span, averaged over those arms;
//! - steady-arm detection on the leading strip's `Rt_stag` (prominence 0.15, width 10 m):
//!   a detection matches an arm within a quarter span whose registration side agrees with
//!   its kind (a peak for the right); unmatched arms are missed, unmatched detections false.

mod checks;
mod measure;
mod table;
mod validate;

pub use checks::{StaggerReport, StaggerValidation, TraceMeasures, TrendCheck, TrendSeries};
pub use measure::{correlation, measure, speed_sweep};
pub use table::{known_disagreement, StaggerTable};
pub use validate::validate_stagger;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dispersion::{DispersionCase, Randomness};
    use crate::error::DatasetError;
    use validate::dispersion_checks;

    #[test]
    fn a_bad_speed_is_refused_by_name_before_any_run() {
        for (field, edit) in [
            (
                "sweep_speeds",
                (|c: &mut StaggerValidation| c.sweep_speeds[0] = -1.0) as fn(&mut _),
            ),
            ("trace_speed", |c| c.trace_speed = f64::NAN),
            ("study_speed", |c| c.study_speed = 0.0),
        ] {
            let mut config = StaggerValidation::default();
            edit(&mut config);
            match validate_stagger(&config, 1, &|_, _| {}) {
                Err(DatasetError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: expected a refusal, got {other:?}"),
            }
        }
    }

    fn case(randomness: Randomness, speed_kmh: f64, std: f64) -> DispersionCase {
        DispersionCase {
            randomness,
            speed_kmh,
            runs: 2,
            x_m: vec![0.0],
            mean: vec![0.0],
            std: vec![std],
            arm_std: [std, std],
        }
    }

    #[test]
    fn fig17_checks_read_the_paper_s_statements() {
        use Randomness::{Both, Lateral, Vertical};
        // Passing: lateral dominant at 100, total falls with speed, vertical grows 1.4x.
        let good = [
            case(Vertical, 100.0, 0.03),
            case(Lateral, 100.0, 0.10),
            case(Both, 100.0, 0.11),
            case(Vertical, 300.0, 0.042),
            case(Lateral, 300.0, 0.08),
            case(Both, 300.0, 0.10),
        ];
        let checks = dispersion_checks(&good);
        assert_eq!(checks.len(), 6);
        assert!(
            checks.iter().all(|c| c.pass && c.figure == "17"),
            "{checks:?}"
        );
        let value = |cs: &[TrendCheck], q: &str| {
            cs.iter().find(|c| c.quantity.contains(q)).unwrap().clone()
        };
        assert!((value(&checks, "over vertical alone").value - 0.10 / 0.03).abs() < 1e-12);
        // The model with the paper's 5–50 Hz band (issue #34): each statement fails where
        // it should.
        let bad = [
            case(Vertical, 100.0, 0.031),
            case(Lateral, 100.0, 0.112),
            case(Both, 100.0, 0.111),
            case(Vertical, 300.0, 0.114),
            case(Lateral, 300.0, 0.076),
            case(Both, 300.0, 0.141),
        ];
        let checks = dispersion_checks(&bad);
        let failed: Vec<(&str, f64)> = checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| (c.quantity.as_str(), c.speed_kmh))
            .collect();
        assert_eq!(failed.len(), 4, "{failed:?}");
        assert!(value(&checks, "both: 300 over 100").value > 1.0);
        assert!(!value(&checks, "vertical alone over lateral").pass);
        assert!(!value(&checks, "vertical alone: 300 over 100").pass);
        let raise_300 = checks
            .iter()
            .find(|c| c.quantity.contains("with the lateral scatter") && c.speed_kmh == 300.0)
            .unwrap();
        assert!(!raise_300.pass && (raise_300.value - 0.141 / 0.114).abs() < 1e-12);
    }

    #[test]
    fn a_bad_dispersion_study_is_refused_before_any_run() {
        let mut config = StaggerValidation::default();
        config.dispersion.as_mut().unwrap().speeds = vec![100.0, f64::INFINITY];
        match validate_stagger(&config, 1, &|_, _| {}) {
            Err(DatasetError::InvalidParameter { field, .. }) => {
                assert_eq!(field, "dispersion.speeds")
            }
            other => panic!("expected a refusal, got {other:?}"),
        }
    }
}
