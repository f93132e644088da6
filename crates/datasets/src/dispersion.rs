//! The paper's Fig. 17 (§4.2): how much the installation's randomness scatters
//! `Rt_stag`, with the nominal stagger and the vertical randomness alone (mast heights,
//! dropper lengths, wear), with the steady arms' lateral scatter alone, and with both.
//!
//! Each case runs `runs` simulations of a centred zig-zag of fixed amplitude at constant
//! speed and reads, at every window, the standard deviation of `Rt_stag` across the runs.
//! The cases of a speed draw from the same seeds, so "both" holds the very masts,
//! droppers and wear of "vertical" and the very arm offsets of "lateral" (each kind of
//! randomness has its own stream, [`crate::scenario`]): the comparison is paired.

use panhead_ocl_model::installation::WearConfig;
use panhead_ocl_model::InstallationConfig;
use serde::{Deserialize, Serialize};

use crate::batch::{simulate_ordered, BatchOptions};
use crate::error::DatasetError;
use crate::scenario::{Scenario, StaggerDraw};
use crate::simulation::StudySetup;

/// Which randomness a case switches on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Randomness {
    /// Mast heights, dropper lengths and contact-wire wear; the arms where nominal.
    Vertical,
    /// The steady arms' lateral scatter alone.
    Lateral,
    /// Both (the paper's scenarios).
    Both,
}

impl Randomness {
    /// The three cases, in the order they are reported.
    pub const ALL: [Randomness; 3] = [Self::Vertical, Self::Lateral, Self::Both];

    /// `installation` with only this case's randomness left on.
    pub fn installation(self, installation: &InstallationConfig) -> InstallationConfig {
        let mut i = installation.clone();
        if self == Self::Vertical {
            i.steady_arm_lateral_std_ratio = 0.0;
        }
        if self == Self::Lateral {
            i.mast_height_std = 0.0;
            i.dropper_length_std = 0.0;
            i.wear = WearConfig {
                max_depth: 0.0,
                rms_depth: 0.0,
                ..i.wear
            };
        }
        i
    }
}

/// What the Fig. 17 study runs.
#[derive(Debug, Clone, PartialEq)]
pub struct DispersionConfig {
    /// Speeds (km/h); the paper's 100, 200 and 300.
    pub speeds: Vec<f64>,
    /// Simulations per case and speed, ≥ 2 (the paper: 100).
    pub runs: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Amplitude of the centred zig-zag (m); the paper's figures use 0.2.
    pub amplitude: f64,
    /// The randomness switched on (paper §4.2).
    pub installation: InstallationConfig,
}

impl Default for DispersionConfig {
    fn default() -> Self {
        Self {
            speeds: vec![100.0, 200.0, 300.0],
            runs: 30,
            seed: 17,
            amplitude: 0.2,
            installation: InstallationConfig::default(),
        }
    }
}

impl DispersionConfig {
    /// Checks every field before any run.
    pub fn validate(&self) -> Result<(), DatasetError> {
        let bad = |field: &str, value: f64, allowed: &str| {
            Err(DatasetError::InvalidParameter {
                field: format!("dispersion.{field}"),
                value,
                allowed: allowed.into(),
            })
        };
        if self.runs < 2 {
            return bad("runs", self.runs as f64, "at least 2 runs per case");
        }
        if self.speeds.is_empty() {
            return bad("speeds", 0.0, "at least one speed");
        }
        for &v in &self.speeds {
            if !(v > 0.0 && v.is_finite()) {
                return bad("speeds", v, "finite and > 0 km/h");
            }
        }
        if !(self.amplitude >= 0.0 && self.amplitude.is_finite()) {
            return bad("amplitude", self.amplitude, "finite and ≥ 0 m");
        }
        Ok(self.installation.validate()?)
    }
}

/// One case at one speed: `Rt_stag`'s mean and standard deviation across the runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DispersionCase {
    /// Which randomness.
    pub randomness: Randomness,
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Simulations.
    pub runs: usize,
    /// Window centres (m).
    pub x_m: Vec<f64>,
    /// Mean of the leading strip's `Rt_stag` at each window.
    pub mean: Vec<f64>,
    /// Standard deviation (n − 1) of the leading strip's `Rt_stag` at each window.
    pub std: Vec<f64>,
    /// Mean over the steady arms of the standard deviation at the window nearest each,
    /// per strip (leading, trailing): the figure the checks compare.
    pub arm_std: [f64; 2],
}

/// Runs the Fig. 17 study on `setup`: for each speed, the three [`Randomness`] cases.
pub fn dispersion(
    setup: &StudySetup,
    config: &DispersionConfig,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<DispersionCase>, DatasetError> {
    config.validate()?;
    let total = config.speeds.len() * Randomness::ALL.len() * config.runs;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let counts = setup.counts()?;
    let mut cases = Vec::new();
    for &speed in &config.speeds {
        for randomness in Randomness::ALL {
            let scenario = Scenario {
                name: "fig17".into(),
                speed_std_kmh: 0.0,
                stagger: StaggerDraw::Independent {
                    amplitude: [config.amplitude; 2],
                    centre: [0.0; 2],
                },
                installation: randomness.installation(&config.installation),
                setup: setup.clone(),
                ..Scenario::default()
            };
            scenario.validate()?;
            let draw = |k: usize| scenario.draw(config.seed, speed, k as u64, counts);
            let rows = simulate_ordered(
                setup,
                scenario.faulty_threshold,
                config.runs,
                &draw,
                &BatchOptions {
                    threads,
                    lanes: None,
                    keep_run: false,
                },
                &|_, _, r| {
                    let near = |x: f64| nearest(&r.windows.centre, x);
                    let arms: Vec<usize> = r.arms.iter().map(|a| near(a.x_m)).collect();
                    let rt = [&r.windows.strips[0].rt, &r.windows.strips[1].rt];
                    progress(
                        done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                        total,
                    );
                    Ok((
                        r.windows.centre.clone(),
                        arms,
                        [rt[0].clone(), rt[1].clone()],
                    ))
                },
            )?;
            cases.push(summarise(randomness, speed, &rows)?);
        }
    }
    Ok(cases)
}

/// The window nearest `x`.
fn nearest(centres: &[f64], x: f64) -> usize {
    (0..centres.len())
        .min_by(|&a, &b| (centres[a] - x).abs().total_cmp(&(centres[b] - x).abs()))
        .unwrap_or(0)
}

type RunRows = (Vec<f64>, Vec<usize>, [Vec<f64>; 2]);

fn summarise(
    randomness: Randomness,
    speed_kmh: f64,
    rows: &[RunRows],
) -> Result<DispersionCase, DatasetError> {
    let (x, arms, _) = &rows[0];
    // Constant speed on one line: every run has the same windows and arms.
    if rows.iter().any(|(xr, ar, _)| xr != x || ar != arms) {
        return Err(DatasetError::InvalidParameter {
            field: "dispersion".into(),
            value: speed_kmh,
            allowed: "runs whose windows line up (constant speed on one line)".into(),
        });
    }
    let stats = |s: usize, i: usize| -> (f64, f64) {
        let v: Vec<f64> = rows.iter().map(|r| r.2[s][i]).collect();
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, var.sqrt())
    };
    let (mean, std): (Vec<f64>, Vec<f64>) = (0..x.len()).map(|i| stats(0, i)).unzip();
    let arm_std =
        [0, 1].map(|s| arms.iter().map(|&i| stats(s, i).1).sum::<f64>() / arms.len().max(1) as f64);
    Ok(DispersionCase {
        randomness,
        speed_kmh,
        runs: rows.len(),
        x_m: x.clone(),
        mean,
        std,
        arm_std,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_case_keeps_only_its_randomness() {
        let all = InstallationConfig::default();
        let v = Randomness::Vertical.installation(&all);
        assert_eq!(v.steady_arm_lateral_std_ratio, 0.0);
        assert_eq!(v.dropper_length_std, all.dropper_length_std);
        let l = Randomness::Lateral.installation(&all);
        assert_eq!(
            (l.mast_height_std, l.dropper_length_std, l.wear.rms_depth),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(
            l.steady_arm_lateral_std_ratio,
            all.steady_arm_lateral_std_ratio
        );
        assert_eq!(Randomness::Both.installation(&all), all);
    }

    #[test]
    fn the_summary_is_the_sample_statistics_at_the_arms() {
        let x = vec![0.0, 1.0, 2.0];
        let rows: Vec<RunRows> = [[1.0, 2.0, 3.0], [3.0, 2.0, 7.0]]
            .iter()
            .map(|rt| (x.clone(), vec![0, 2], [rt.to_vec(), rt.to_vec()]))
            .collect();
        let c = summarise(Randomness::Both, 100.0, &rows).unwrap();
        assert_eq!(c.mean, vec![2.0, 2.0, 5.0]);
        let s2 = 2f64.sqrt();
        assert_eq!(c.std, vec![s2, 0.0, 2.0 * s2]);
        assert!((c.arm_std[0] - 1.5 * s2).abs() < 1e-12);
    }

    #[test]
    fn one_run_per_case_is_refused() {
        let config = DispersionConfig {
            runs: 1,
            ..DispersionConfig::default()
        };
        let e = dispersion(&StudySetup::default(), &config, 1, &|_, _| {}).unwrap_err();
        assert!(e.to_string().contains("dispersion.runs"), "{e}");
    }
}
