//! The paper's scenarios (Table 2, §5.1.1) as data, and the seeded draw of one
//! simulation: speed, stagger, disturbed steady arms and installation randomness.
//!
//! The paper describes the stagger draw twice: §5.1.1 draws `St_ct` in ±15 cm and then
//! `St_amp` within `±(30 − |St_ct|)` cm (so the wire stays within 30 cm of the pantograph
//! centre); §5.1.2 states uniform `St_amp` in [0, 0.3] m and `St_ct` in [−0.07, 0.07] m.
//! Both are [`StaggerDraw`]s; the presets use §5.1.1, whose rule the text spells out.
//!
//! A simulation's seed derives from (dataset seed, scenario name, nominal speed, index)
//! alone ([`simulation_seed`]), and each quantity draws from its own ChaCha8 stream of it,
//! so any subset of a dataset regenerates bit for bit.

use panhead_interaction_solver::SpeedProfile;
use panhead_ocl_model::InstallationConfig;
use panhead_sensor::{Acquisition, SensorModel};
use serde::{Deserialize, Serialize};

use crate::error::{check, DatasetError};
use crate::setup::StudySetup;

mod draw;

pub use draw::{simulation_seed, Conditions, SimulationDraw};

/// How `St_amp` and `St_ct` are drawn (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "rule", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum StaggerDraw {
    /// §5.1.1: `St_ct ~ U(−centre_max, centre_max)`, then
    /// `St_amp ~ U(0, lateral_limit − |St_ct|)`.
    Limited {
        /// Largest |`St_ct`| (m), ≥ 0; paper 0.15.
        centre_max: f64,
        /// Largest lateral position of the wire's nominal zig-zag (m), > `centre_max`;
        /// paper 0.30.
        lateral_limit: f64,
    },
    /// §5.1.2: independent uniform draws.
    Independent {
        /// `St_amp` range (m), `[min, max]` with 0 ≤ min ≤ max.
        amplitude: [f64; 2],
        /// `St_ct` range (m), `[min, max]` with min ≤ max.
        centre: [f64; 2],
    },
}

/// How the speed varies along each run of a scenario, around the run's drawn speed `V`
/// (the paper's runs are at constant speed: `none`). Profiles are against the
/// pantograph's position from the line's first support, so a run's features see the same
/// speed at the same place whatever its duration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum SpeedVariation {
    /// Constant speed `V`.
    #[default]
    None,
    /// A linear change with distance from `V·(1 − change/2)` at the first support to
    /// `V·(1 + change/2)` at the last: accelerating for `change > 0`, braking below.
    Ramp {
        /// Relative change over the line, in (−2, 2); 0.2 is ±10 % about `V`.
        change: f64,
    },
    /// A [`Self::Ramp`] whose change each run draws for itself, uniform in
    /// `[−change_max, change_max]` (its own seeded stream): braking, nearly constant and
    /// accelerating runs in one dataset, for models that serve a train whatever it does.
    DrawnRamp {
        /// Largest relative change over the line, in [0, 2).
        change_max: f64,
    },
    /// `V·(1 + amplitude·sin(2π·x/wavelength))`, as a profile linear between 16 knots a
    /// wavelength.
    Sine {
        /// Relative amplitude, in [0, 1).
        amplitude: f64,
        /// Wavelength along the line (m), > 0.
        wavelength_m: f64,
    },
}

impl SpeedVariation {
    /// Whether the speed is constant.
    pub fn is_none(&self) -> bool {
        *self == Self::None
    }

    /// Checks the shape.
    pub fn validate(&self) -> Result<(), DatasetError> {
        match *self {
            Self::None => Ok(()),
            Self::Ramp { change } => check(
                "speed_variation.change",
                change,
                change.abs() < 2.0,
                "finite and in (−2, 2)",
            ),
            Self::DrawnRamp { change_max } => check(
                "speed_variation.change_max",
                change_max,
                (0.0..2.0).contains(&change_max),
                "finite and in [0, 2)",
            ),
            Self::Sine {
                amplitude,
                wavelength_m,
            } => {
                check(
                    "speed_variation.amplitude",
                    amplitude,
                    (0.0..1.0).contains(&amplitude),
                    "finite and in [0, 1)",
                )?;
                check(
                    "speed_variation.wavelength_m",
                    wavelength_m,
                    wavelength_m > 0.0,
                    "finite and > 0 m",
                )
            }
        }
    }

    /// This variation as one run has it, `u` a uniform draw in [0, 1) of the run's own:
    /// a [`Self::DrawnRamp`] becomes the [`Self::Ramp`] of change
    /// `change_max·(2u − 1)`, the other shapes stay as they are.
    pub fn for_run(&self, u: f64) -> Self {
        match *self {
            Self::DrawnRamp { change_max } => Self::Ramp {
                change: change_max * (2.0 * u - 1.0),
            },
            other => other,
        }
    }

    /// The speed profile of a run at speed `v_kmh` on a line `length` (m) long, `None`
    /// for a constant speed. A [`Self::DrawnRamp`] is drawn per run ([`Self::for_run`]);
    /// here it gives its steepest braking ramp, whose slowest speed and steps bound those
    /// of every run it draws.
    pub fn profile(&self, v_kmh: f64, length: f64) -> Option<SpeedProfile> {
        match *self {
            Self::None => None,
            Self::DrawnRamp { change_max } => Self::Ramp {
                change: -change_max,
            }
            .profile(v_kmh, length),
            Self::Ramp { change } => Some(SpeedProfile::over_position(vec![
                [0.0, v_kmh * (1.0 - change / 2.0)],
                [length, v_kmh * (1.0 + change / 2.0)],
            ])),
            Self::Sine {
                amplitude,
                wavelength_m,
            } => {
                let step = wavelength_m / 16.0;
                let knots = (length / step).ceil() as usize;
                Some(SpeedProfile::over_position(
                    (0..=knots)
                        .map(|k| {
                            let x = k as f64 * step;
                            let phase = std::f64::consts::TAU * x / wavelength_m;
                            [x, v_kmh * (1.0 + amplitude * phase.sin())]
                        })
                        .collect(),
                ))
            }
        }
    }
}

impl Default for StaggerDraw {
    fn default() -> Self {
        Self::Limited {
            centre_max: 0.15,
            lateral_limit: 0.30,
        }
    }
}

/// One scenario: how each simulation's conditions are drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct Scenario {
    /// Name, part of every simulation's seed (letters, digits, `-`, `_`).
    pub name: String,
    /// σ of each simulation's speed around the nominal speed (km/h), ≥ 0; paper 2.5.
    pub speed_std_kmh: f64,
    /// How the speed varies along each run (the paper: not at all; left out of files
    /// then, so constant-speed manifests keep their bytes).
    #[serde(skip_serializing_if = "SpeedVariation::is_none")]
    pub speed_variation: SpeedVariation,
    /// The stagger draw.
    pub stagger: StaggerDraw,
    /// Installation randomness (paper §4.2).
    pub installation: InstallationConfig,
    /// Steady arms given an extra lateral offset, of the line's 13; Sc1 0, Sc2 3, Sc3 1.
    pub disturbed_arms: usize,
    /// Mean magnitude of that offset (m), ≥ 0; paper 0.05 (its sign is random).
    pub disturbance_mean: f64,
    /// σ of its magnitude (m), ≥ 0; paper 0.02.
    pub disturbance_std: f64,
    /// A steady arm is faulty when its deviation from nominal exceeds this (m), > 0;
    /// paper 0.05.
    pub faulty_threshold: f64,
    /// The line, pantograph, integration and processing (the paper's by default).
    pub setup: StudySetup,
    /// Relative scatter of each run's strip mass, in [0, 0.5): both strips' material
    /// densities (graphite and carrier) scaled by `1 + s·U(−1, 1)`, as worn or replaced
    /// carbon strips differ in mass; the stiffness stays. 0 (the paper's nominal strip,
    /// left out of files then) by default.
    #[serde(skip_serializing_if = "is_zero")]
    pub strip_mass_scatter: f64,
    /// Scatter of each run's right/left asymmetry of the graphite's mass, in [0, 1): the
    /// strips' `graphite_asymmetry` is `s·U(−1, 1)` (the right half that much heavier, the
    /// left lighter), as a strip worn more on one side weighs. 0 (left out of files then)
    /// by default.
    #[serde(skip_serializing_if = "is_zero")]
    pub strip_asymmetry_scatter: f64,
    /// The strips' accelerometers and recorder (`[sensors]`; the paper's ideal signals by
    /// default, left out of files then, so manifests keep their bytes).
    #[serde(skip_serializing_if = "SensorModel::is_ideal")]
    pub sensors: SensorModel,
}

impl Default for Scenario {
    /// Scenario 1 of the paper.
    fn default() -> Self {
        Self {
            name: "sc1".into(),
            speed_std_kmh: 2.5,
            speed_variation: SpeedVariation::None,
            stagger: StaggerDraw::default(),
            installation: InstallationConfig::default(),
            disturbed_arms: 0,
            disturbance_mean: 0.05,
            disturbance_std: 0.02,
            faulty_threshold: 0.05,
            setup: StudySetup::default(),
            sensors: SensorModel::default(),
            strip_mass_scatter: 0.0,
            strip_asymmetry_scatter: 0.0,
        }
    }
}

/// What a scenario's runs are recorded under beyond the paper's ideal conditions: a speed
/// that varies, strips of scattered mass and asymmetry, a monitoring train's sensors. The
/// `[conditions]` of a reproduce profile, applied to each of its scenarios; the paper's
/// constant speed, nominal strips and ideal signals by default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecordingConditions {
    /// [`Scenario::speed_variation`].
    pub speed_variation: SpeedVariation,
    /// [`Scenario::strip_mass_scatter`].
    pub strip_mass_scatter: f64,
    /// [`Scenario::strip_asymmetry_scatter`].
    pub strip_asymmetry_scatter: f64,
    /// [`Scenario::sensors`].
    pub sensors: SensorModel,
}

impl RecordingConditions {
    /// Whether these are the paper's conditions (every field at its default).
    pub fn is_paper(&self) -> bool {
        *self == Self::default()
    }

    /// `scenario` recorded under these conditions (its own setting of each replaced).
    pub fn apply(&self, scenario: &mut Scenario) {
        scenario.speed_variation = self.speed_variation;
        scenario.strip_mass_scatter = self.strip_mass_scatter;
        scenario.strip_asymmetry_scatter = self.strip_asymmetry_scatter;
        scenario.sensors = self.sensors;
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

fn one() -> f64 {
    1.0
}

impl Scenario {
    /// A preset by name: `sc1`, `sc2` or `sc3` (paper Table 2).
    pub fn preset(name: &str) -> Option<Self> {
        let disturbed_arms = match name {
            "sc1" => 0,
            "sc2" => 3,
            "sc3" => 1,
            _ => return None,
        };
        Some(Self {
            name: name.into(),
            disturbed_arms,
            ..Self::default()
        })
    }

    /// Parses a TOML scenario (missing keys take Scenario 1's values) and checks it.
    pub fn from_toml_str(text: &str) -> Result<Self, DatasetError> {
        let s: Self = toml::from_str(text).map_err(|e| DatasetError::Parse(e.to_string()))?;
        s.validate()?;
        Ok(s)
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), DatasetError> {
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err(DatasetError::InvalidName(self.name.clone()));
        }
        let v = self.speed_std_kmh;
        check("speed_std_kmh", v, v >= 0.0, "finite and ≥ 0 km/h")?;
        self.speed_variation.validate()?;
        match &self.stagger {
            StaggerDraw::Limited {
                centre_max,
                lateral_limit,
            } => {
                check(
                    "stagger.centre_max",
                    *centre_max,
                    *centre_max >= 0.0,
                    "finite and ≥ 0 m",
                )?;
                check(
                    "stagger.lateral_limit",
                    *lateral_limit,
                    *lateral_limit > *centre_max,
                    &format!("finite and above stagger.centre_max ({centre_max} m)"),
                )?;
            }
            StaggerDraw::Independent { amplitude, centre } => {
                check(
                    "stagger.amplitude[0]",
                    amplitude[0],
                    amplitude[0] >= 0.0,
                    "finite and ≥ 0 m",
                )?;
                check(
                    "stagger.amplitude[1]",
                    amplitude[1],
                    amplitude[1] >= amplitude[0],
                    &format!("finite and ≥ stagger.amplitude[0] ({} m)", amplitude[0]),
                )?;
                check("stagger.centre[0]", centre[0], true, "finite")?;
                check(
                    "stagger.centre[1]",
                    centre[1],
                    centre[1] >= centre[0],
                    &format!("finite and ≥ stagger.centre[0] ({} m)", centre[0]),
                )?;
            }
        }
        self.installation.validate()?;
        let (m, s) = (self.disturbance_mean, self.disturbance_std);
        check("disturbance_mean", m, m >= 0.0, "finite and ≥ 0 m")?;
        check("disturbance_std", s, s >= 0.0, "finite and ≥ 0 m")?;
        let t = self.faulty_threshold;
        check("faulty_threshold", t, t > 0.0, "finite and > 0 m")?;
        let m = self.strip_mass_scatter;
        check(
            "strip_mass_scatter",
            m,
            (0.0..0.5).contains(&m),
            "finite and in [0, 0.5)",
        )?;
        let a = self.strip_asymmetry_scatter;
        check(
            "strip_asymmetry_scatter",
            a,
            (0.0..1.0).contains(&a),
            "finite and in [0, 1)",
        )?;
        self.setup.validate()?;
        // The recorder's rate against the simulation's, before any work.
        Acquisition::new(&self.sensors, self.setup.integration.dt)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_variations_follow_their_shapes() {
        assert_eq!(SpeedVariation::None.profile(200.0, 770.0), None);
        let ramp = SpeedVariation::Ramp { change: -0.2 }
            .profile(200.0, 770.0)
            .unwrap();
        let want = [[0.0, 220.0], [770.0, 180.0]];
        assert_eq!(ramp.points.len(), 2);
        for (p, w) in ramp.points.iter().zip(want) {
            assert!(
                (p[0] - w[0]).abs() < 1e-12 && (p[1] - w[1]).abs() < 1e-9,
                "{p:?}"
            );
        }
        let sine = SpeedVariation::Sine {
            amplitude: 0.1,
            wavelength_m: 220.0,
        }
        .profile(100.0, 770.0)
        .unwrap();
        // 16 knots a wavelength over the line, the crest a quarter wavelength in.
        assert_eq!(sine.points.len(), 57);
        assert!((sine.points[4][0] - 55.0).abs() < 1e-12);
        assert!((sine.points[4][1] - 110.0).abs() < 1e-9);
        assert!(sine.points.last().unwrap()[0] >= 770.0);
        sine.validate("speed").unwrap();
        for (bad, field) in [
            (
                SpeedVariation::Ramp { change: 2.0 },
                "speed_variation.change",
            ),
            (
                SpeedVariation::DrawnRamp { change_max: -0.1 },
                "speed_variation.change_max",
            ),
            (
                SpeedVariation::DrawnRamp {
                    change_max: f64::NAN,
                },
                "speed_variation.change_max",
            ),
            (
                SpeedVariation::Sine {
                    amplitude: 1.0,
                    wavelength_m: 100.0,
                },
                "speed_variation.amplitude",
            ),
            (
                SpeedVariation::Sine {
                    amplitude: 0.1,
                    wavelength_m: 0.0,
                },
                "speed_variation.wavelength_m",
            ),
        ] {
            match bad.validate() {
                Err(DatasetError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{bad:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_drawn_ramp_gives_each_run_its_own_change() {
        let counts = StudySetup::default().counts().unwrap();
        let plain = Scenario::preset("sc1").unwrap();
        let drawn = Scenario {
            speed_variation: SpeedVariation::DrawnRamp { change_max: 0.2 },
            ..plain.clone()
        };
        let changes: Vec<f64> = (0..200)
            .map(|i| {
                let (a, b) = (
                    plain.draw(11, 300.0, i, counts).unwrap(),
                    drawn.draw(11, 300.0, i, counts).unwrap(),
                );
                // The other draws are those of constant speed.
                assert_eq!(a.installation, b.installation);
                assert_eq!(a.conditions.speed_kmh, b.conditions.speed_kmh);
                assert_eq!(a.conditions.st_amp, b.conditions.st_amp);
                let p = b.conditions.speed_profile.unwrap().points;
                let v = b.conditions.speed_kmh;
                // A ramp from V·(1 − c/2) to V·(1 + c/2): c from its ends.
                let c = (p[1][1] - p[0][1]) / v;
                assert!(((p[0][1] + p[1][1]) / 2.0 - v).abs() < 1e-9 * v);
                c
            })
            .collect();
        assert!(changes.iter().all(|c| c.abs() <= 0.2 + 1e-12));
        // Uniform on [−0.2, 0.2]: both signs, the mean near 0, the spread 0.4/√12.
        let mean = changes.iter().sum::<f64>() / 200.0;
        let sd = (changes.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / 199.0).sqrt();
        assert!(mean.abs() < 0.02, "{mean}");
        assert!((sd - 0.4 / 12f64.sqrt()).abs() < 0.015, "{sd}");
        // The same seed, the same run.
        assert_eq!(
            drawn.draw(11, 300.0, 5, counts).unwrap().conditions,
            drawn.draw(11, 300.0, 5, counts).unwrap().conditions
        );
    }

    #[test]
    fn a_speed_variation_leaves_the_draws_alone() {
        let counts = StudySetup::default().counts().unwrap();
        let plain = Scenario::preset("sc3").unwrap();
        let varied = Scenario {
            speed_variation: SpeedVariation::Ramp { change: 0.2 },
            ..plain.clone()
        };
        let (a, b) = (
            plain.draw(7, 200.0, 3, counts).unwrap(),
            varied.draw(7, 200.0, 3, counts).unwrap(),
        );
        assert_eq!(a.installation, b.installation);
        assert_eq!(a.conditions.st_amp, b.conditions.st_amp);
        assert_eq!(a.conditions.disturbed, b.conditions.disturbed);
        assert_eq!(a.conditions.speed_profile, None);
        let v = b.conditions.speed_kmh;
        assert_eq!(
            b.conditions.speed_profile.unwrap().points,
            vec![[0.0, 0.9 * v], [counts.length, 1.1 * v]]
        );
        // Constant-speed scenarios keep their serialised form.
        assert!(!serde_json::to_string(&plain)
            .unwrap()
            .contains("speed_variation"));
        assert!(serde_json::to_string(&varied)
            .unwrap()
            .contains("speed_variation"));
    }
}
