//! One simulation as a user describes it in a file (`panhead simulate --config RUN.toml`).

use panhead_interaction_solver::SpeedProfile;
use panhead_sensor::SensorModel;
use serde::{Deserialize, Serialize};

use crate::error::{check, DatasetError};
use crate::scenario::{Conditions, SimulationDraw};
use crate::setup::StudySetup;

/// One simulation as a user describes it (`panhead simulate --config RUN.toml`): given
/// speed and stagger, installation randomness from a seed, optional disturbed arms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct RunConfig {
    /// Speed (km/h), > 0; paper's Figs. 5–8: 300.
    pub speed_kmh: f64,
    /// A speed that varies along the run instead (knots against time since the start or
    /// against the pantograph's position on the line); `speed_kmh` then only names the run.
    pub speed_profile: Option<SpeedProfile>,
    /// Stagger amplitude `St_amp` (m), ≥ 0.
    pub st_amp: f64,
    /// Stagger centre `St_ct` (m).
    pub st_ct: f64,
    /// Seed of the installation randomness.
    pub seed: u64,
    /// Installation randomness (paper §4.2); `InstallationConfig::none()` for none.
    pub installation: panhead_ocl_model::InstallationConfig,
    /// Extra lateral offsets of chosen steady arms (support index 1–13, m).
    pub disturbed: Vec<panhead_ocl_model::SteadyArmOffset>,
    /// A steady arm is faulty when its deviation from nominal exceeds this (m), > 0.
    pub faulty_threshold: f64,
    /// The line, pantograph, integration and processing.
    pub setup: StudySetup,
    /// The strips' accelerometers and recorder (`[sensors]`; ideal by default).
    #[serde(skip_serializing_if = "SensorModel::is_ideal")]
    pub sensors: SensorModel,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            speed_kmh: 300.0,
            speed_profile: None,
            st_amp: 0.2,
            st_ct: 0.0,
            seed: 1,
            installation: panhead_ocl_model::InstallationConfig::default(),
            disturbed: Vec::new(),
            faulty_threshold: 0.05,
            setup: StudySetup::default(),
            sensors: SensorModel::default(),
        }
    }
}

impl RunConfig {
    /// Parses a TOML run (missing keys take their defaults).
    pub fn from_toml_str(text: &str) -> Result<Self, DatasetError> {
        toml::from_str(text).map_err(|e| DatasetError::Parse(e.to_string()))
    }

    /// Checks the run and draws its installation.
    pub fn draw(&self) -> Result<SimulationDraw, DatasetError> {
        self.setup.validate()?;
        check(
            "speed_kmh",
            self.speed_kmh,
            self.speed_kmh > 0.0,
            "finite and > 0 km/h",
        )?;
        check(
            "st_amp",
            self.st_amp,
            self.st_amp >= 0.0,
            "finite and ≥ 0 m",
        )?;
        check("st_ct", self.st_ct, true, "finite")?;
        if let Some(p) = &self.speed_profile {
            p.validate("speed_profile")?;
        }
        check(
            "faulty_threshold",
            self.faulty_threshold,
            self.faulty_threshold > 0.0,
            "finite and > 0 m",
        )?;
        panhead_sensor::Acquisition::new(&self.sensors, self.setup.integration.dt)?;
        let counts = self.setup.counts()?;
        let installation = panhead_ocl_model::InstallationSample::draw(
            &self.installation,
            counts,
            self.st_amp,
            self.seed,
        )?;
        Ok(SimulationDraw {
            conditions: Conditions {
                index: 0,
                seed: self.seed,
                speed_kmh: self.speed_kmh,
                speed_profile: self.speed_profile.clone(),
                st_amp: self.st_amp,
                st_ct: self.st_ct,
                disturbed: self.disturbed.clone(),
                strip_mass_factor: 1.0,
                strip_asymmetry: 0.0,
            },
            installation,
            sensors: self.sensors,
        })
    }
}
