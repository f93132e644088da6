//! The paper's line and how a run covers it (paper §5.1.1): the EN 50318 simple catenary
//! over 14 spans (770 m, 13 steady arms), the pantograph running from just past the first
//! support to just before the last, and the section the windows and features cover.

use panhead_interaction_solver::Trajectory;
use panhead_ocl_model::{Catenary, CatenaryConfig, InstallationSample};
use serde::{Deserialize, Serialize};

use crate::error::DatasetError;

/// The line of a study and the extent of its runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LineConfig {
    /// The catenary; the default is EN 50318's over 14 spans (the paper's 770 m).
    pub catenary: CatenaryConfig,
    /// Distance of the pantograph's start from the first support and of its end from the
    /// last (m), ≥ 0.
    pub margin: f64,
}

impl Default for LineConfig {
    fn default() -> Self {
        let mut catenary = CatenaryConfig::default();
        catenary.geometry.spans = 14;
        Self {
            catenary,
            margin: 5.0,
        }
    }
}

/// A built line: the catenary and where runs start, end and are evaluated.
#[derive(Debug, Clone)]
pub struct Line {
    catenary: Catenary,
    supports: Vec<f64>,
    margin: f64,
}

impl Line {
    /// Builds the nominal line (no installation randomness).
    pub fn new(config: &LineConfig) -> Result<Self, DatasetError> {
        Self::from_catenary(Catenary::new(&config.catenary)?, config.margin)
    }

    /// Builds the line with one draw of installation randomness (mast heights, dropper
    /// lengths).
    pub fn with_installation(
        config: &LineConfig,
        installation: &InstallationSample,
    ) -> Result<Self, DatasetError> {
        Self::from_catenary(
            Catenary::with_installation(&config.catenary, installation)?,
            config.margin,
        )
    }

    fn from_catenary(catenary: Catenary, margin: f64) -> Result<Self, DatasetError> {
        let supports: Vec<f64> = catenary.supports().iter().map(|s| s.x).collect();
        let length = supports[supports.len() - 1] - supports[0];
        let span = length / (supports.len() - 1) as f64;
        if !(margin >= 0.0 && margin < span / 2.0) {
            return Err(DatasetError::InvalidParameter {
                field: "line.margin".into(),
                value: margin,
                allowed: format!("≥ 0 and below half a span ({} m)", span / 2.0),
            });
        }
        Ok(Self {
            catenary,
            supports,
            margin,
        })
    }

    /// The catenary model.
    pub fn catenary(&self) -> &Catenary {
        &self.catenary
    }

    /// Support positions (m), end anchors included.
    pub fn supports(&self) -> &[f64] {
        &self.supports
    }

    /// Positions of the steady arms (m): every support but the two end anchors.
    pub fn steady_arms(&self) -> &[f64] {
        &self.supports[1..self.supports.len() - 1]
    }

    /// Mean span length (m).
    pub fn span(&self) -> f64 {
        (self.supports[self.supports.len() - 1] - self.supports[0])
            / (self.supports.len() - 1) as f64
    }

    /// Where the pantograph's reference point starts (m).
    pub fn run_start(&self) -> f64 {
        self.supports[0] + self.margin
    }

    /// How long a run at `speed_kmh` takes from its start to `margin` before the last
    /// support, less the half strip spacing `lead` (m) so the leading strip stays on the
    /// line (s).
    pub fn duration(&self, speed_kmh: f64, lead: f64) -> f64 {
        (self.run_end(lead) - self.run_start()) / (speed_kmh / 3.6)
    }

    /// Where a run's reference ends (m): `margin` before the last support, less the half
    /// strip spacing `lead` (m).
    pub fn run_end(&self, lead: f64) -> f64 {
        self.supports[self.supports.len() - 1] - self.margin - lead
    }

    /// How long a run that follows `trajectory` (from [`Self::run_start`]) takes to its
    /// end (s).
    pub fn duration_of(&self, trajectory: &Trajectory, lead: f64) -> f64 {
        trajectory.time_at(self.run_end(lead))
    }

    /// The evaluated section (m): from half a span past the first support to half a span
    /// before the last, so every steady arm has half a span of windows on both sides and
    /// the start of the run lies outside it.
    pub fn section(&self) -> (f64, f64) {
        let half = self.span() / 2.0;
        (
            self.supports[0] + half,
            self.supports[self.supports.len() - 1] - half,
        )
    }
}
