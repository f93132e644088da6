//! The figures of the signal and of the paper's trends: Fig. 8 (SAWP and `Rt_stag` along
//! the line), Fig. 11 (extremes against `St_amp`), Fig. 17 (dispersion) and Fig. 18 (mean
//! maximum against speed).

use std::path::Path;

use panhead_datasets::{DispersionCase, Randomness};

use super::super::plot::{Figure, Mark};
use super::super::{dataset_dir, speed_key, Profile};
use super::{series, xy, zip, Fig08, Fig18};
use crate::error::StudyError;

pub(super) fn fig08(f: &Fig08) -> Figure {
    Figure {
        name: "fig08".into(),
        grid: (3, 1),
        panel_size: (900, 300),
        panels: vec![
            xy(
                &format!("(a) SAWP, leading strip, {} km/h", f.speed_kmh),
                "x (m)",
                "SAWP ((m/s²)²)",
                vec![
                    series("right sensor", zip(&f.x, &f.sawp[0]), Mark::Line),
                    series("left sensor", zip(&f.x, &f.sawp[1]), Mark::Line),
                ],
            ),
            xy(
                "(b) Rt_stag",
                "x (m)",
                "Rt_stag",
                vec![
                    series("leading", zip(&f.x, &f.rt[0]), Mark::Line),
                    series("trailing", zip(&f.x, &f.rt[1]), Mark::Line),
                ],
            ),
            xy(
                "(c) contact wire lateral position",
                "x (m)",
                "y (m)",
                vec![series("", zip(&f.x, &f.lateral), Mark::Line)],
            ),
        ],
    }
}

pub(super) fn fig11(dir: &Path, profile: &Profile) -> Result<Figure, StudyError> {
    let cols = [
        "st_amp".to_string(),
        "leading_rt_rel_max_mean".to_string(),
        "leading_rt_rel_min_mean".to_string(),
    ];
    let mut s = Vec::new();
    for &speed in &profile.speeds_kmh {
        let path = dataset_dir(dir, "sc1", speed).join("table3.csv");
        let t = panhead_ml::Features::from_csv_columns(&path, &cols)?;
        let rows: Vec<&[f64]> = (0..t.rows()).map(|i| t.row(i)).collect();
        let v = speed_key(speed);
        s.push(series(
            &format!("maxima, {v} km/h"),
            rows.iter().map(|r| (r[0], r[1])).collect(),
            Mark::Points,
        ));
        s.push(series(
            &format!("minima, {v} km/h"),
            rows.iter().map(|r| (r[0], r[2])).collect(),
            Mark::Points,
        ));
    }
    Ok(Figure {
        name: "fig11".into(),
        grid: (1, 1),
        panel_size: (800, 520),
        panels: vec![xy(
            "Rt_stag extremes against St_amp (Scenario 1)",
            "St_amp (m)",
            "mean relative extremum of Rt_stag",
            s,
        )],
    })
}

pub(super) fn fig17(cases: &[DispersionCase]) -> Figure {
    let band = |c: &DispersionCase, name: &str, sign: f64, mark: Mark| {
        series(
            &format!("{name} {} 2σ", if sign > 0.0 { "+" } else { "−" }),
            c.x_m
                .iter()
                .zip(c.mean.iter().zip(&c.std))
                .map(|(&x, (m, s))| (x, m + sign * 2.0 * s))
                .collect(),
            mark,
        )
    };
    let mut speeds: Vec<f64> = cases.iter().map(|c| c.speed_kmh).collect();
    speeds.dedup();
    let panels = speeds
        .iter()
        .map(|&v| {
            let find = |r: Randomness| cases.iter().find(|c| c.speed_kmh == v && c.randomness == r);
            let mut s = Vec::new();
            if let Some(c) = find(Randomness::Both) {
                s.push(series(
                    "mean, both",
                    c.x_m.iter().copied().zip(c.mean.iter().copied()).collect(),
                    Mark::Line,
                ));
                s.push(band(c, "both", 1.0, Mark::Line));
                s.push(band(c, "both", -1.0, Mark::Line));
            }
            if let Some(c) = find(Randomness::Vertical) {
                s.push(band(c, "vertical only", 1.0, Mark::Dashed));
                s.push(band(c, "vertical only", -1.0, Mark::Dashed));
            }
            let std = |r: Randomness| find(r).map_or(f64::NAN, |c| c.arm_std[0]);
            xy(
                &format!(
                    "{v} km/h: std at the arms {:.3} vertical, {:.3} lateral, {:.3} both",
                    std(Randomness::Vertical),
                    std(Randomness::Lateral),
                    std(Randomness::Both)
                ),
                "x (m)",
                "Rt_stag (leading)",
                s,
            )
        })
        .collect::<Vec<_>>();
    Figure {
        name: "fig17".into(),
        grid: (panels.len().max(1), 1),
        panel_size: (900, 320),
        panels,
    }
}

pub(super) fn fig18(f: &Fig18) -> Figure {
    let pick = |k: usize| f.points.iter().map(|(v, m)| (*v, m[k])).collect();
    Figure {
        name: "fig18".into(),
        grid: (1, 1),
        panel_size: (800, 480),
        panels: vec![xy(
            "Mean relative maximum of Rt_stag against speed (St_amp 0.2 m)",
            "speed (km/h)",
            "mean relative maximum of Rt_stag",
            vec![
                series("leading", pick(0), Mark::Line),
                series("trailing", pick(1), Mark::Line),
                series(
                    "paper (leading)",
                    vec![(40.0, 1.05), (300.0, 0.8)],
                    Mark::Points,
                ),
            ],
        )],
    }
}
