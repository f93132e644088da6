//! The study's sizes: the `smoke`, `quick` and `paper` profiles, or one from a TOML file.

use panhead_datasets::{RecordingConditions, Scenario, StudySetup};
use serde::{Deserialize, Serialize};

use crate::error::StudyError;

/// Simulations per nominal speed of each scenario (paper Table 2: 600 / 500 / 200).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Runs {
    /// Scenario 1 (stagger regressors), ≥ the folds.
    pub sc1: u64,
    /// Scenario 2 (steady-arm classifier).
    pub sc2: u64,
    /// Scenario 3 (held-out scoring of both), ≥ 1.
    pub sc3: u64,
}

/// Base models each search may try (the paper's H2O runs: up to 150 regression and 100
/// classification models).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// `M_St_amp` and `M_St_ct`.
    pub regression: usize,
    /// `M_SA` (and `sa_paper8`).
    pub classification: usize,
    /// `M_y`, whose table holds every arm (about 12 rows a run): smoke 6, quick 20,
    /// paper 40. Profiles written before it read 20.
    #[serde(default = "default_arm_budget")]
    pub arm_lateral: usize,
}

fn default_arm_budget() -> usize {
    20
}

/// What `panhead reproduce` makes. A file (`--config`) may leave out any key: it takes
/// the `smoke` profile's value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Profile {
    /// Name (letters, digits, `-`, `_`).
    pub name: String,
    /// Seed of the datasets and of every model search.
    pub seed: u64,
    /// Nominal speeds (km/h), each > 0, at most 8, no repeats; paper 100, 200, 300.
    pub speeds_kmh: Vec<f64>,
    /// Simulations per speed.
    pub runs: Runs,
    /// Folds of every cross-validation, 2 to 20; paper 10.
    pub folds: usize,
    /// Model budget of the searches.
    pub models: Budget,
    /// Shuffles per feature of the permutation importance, 1 to 100.
    pub importance_repeats: usize,
    /// Speeds of Fig. 18's sweep (km/h), centred 0.2 m stagger, at most 16.
    pub sweep_speeds_kmh: Vec<f64>,
    /// Simulations per case and speed of Fig. 17's dispersion study (the paper: 100),
    /// 2 to 1000; at the profile's speeds.
    pub fig17_runs: usize,
    /// The line, pantograph, integration and processing of every simulation.
    pub setup: StudySetup,
    /// What every scenario's runs are recorded under (`[conditions]`: `speed_variation`,
    /// `strip_mass_scatter`, `strip_asymmetry_scatter`, `[conditions.sensors]`), so that
    /// the models learn from a monitoring train's signals; the paper's ideal conditions by
    /// default (left out of files then). The figures' own runs keep the paper's.
    #[serde(skip_serializing_if = "RecordingConditions::is_paper")]
    pub conditions: RecordingConditions,
}

impl Default for Profile {
    fn default() -> Self {
        Self::smoke()
    }
}

impl Profile {
    /// A few simulations per speed: the whole pipeline in minutes, numbers only indicative.
    pub fn smoke() -> Self {
        Self {
            name: "smoke".into(),
            seed: 2022,
            speeds_kmh: vec![100.0, 200.0, 300.0],
            runs: Runs {
                sc1: 8,
                sc2: 8,
                sc3: 4,
            },
            folds: 4,
            models: Budget {
                regression: 6,
                classification: 6,
                arm_lateral: 6,
            },
            importance_repeats: 2,
            sweep_speeds_kmh: vec![100.0, 200.0, 300.0],
            fig17_runs: 3,
            setup: StudySetup::default(),
            conditions: RecordingConditions::default(),
        }
    }

    /// About a tenth of the paper's simulations.
    pub fn quick() -> Self {
        Self {
            name: "quick".into(),
            runs: Runs {
                sc1: 60,
                sc2: 50,
                sc3: 20,
            },
            folds: 10,
            models: Budget {
                regression: 20,
                classification: 20,
                arm_lateral: 20,
            },
            importance_repeats: 5,
            sweep_speeds_kmh: vec![40.0, 70.0, 100.0, 150.0, 200.0, 250.0, 300.0],
            fig17_runs: 20,
            ..Self::smoke()
        }
    }

    /// The paper's study: 3,900 simulations, its model budget.
    pub fn paper() -> Self {
        Self {
            name: "paper".into(),
            runs: Runs {
                sc1: 600,
                sc2: 500,
                sc3: 200,
            },
            models: Budget {
                regression: 150,
                classification: 100,
                arm_lateral: 40,
            },
            fig17_runs: 100,
            ..Self::quick()
        }
    }

    /// Parses a stored profile (`profile.json`), one written before a setting existed
    /// read as it was made ([`StudySetup::legacy_json`]).
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        let mut value: serde_json::Value = serde_json::from_str(text)?;
        if let Some(setup) = value.get_mut("setup") {
            StudySetup::legacy_json(setup);
        }
        serde_json::from_value(value)
    }

    /// A profile by name.
    pub fn named(name: &str) -> Result<Self, StudyError> {
        match name {
            "smoke" => Ok(Self::smoke()),
            "quick" => Ok(Self::quick()),
            "paper" => Ok(Self::paper()),
            _ => Err(StudyError::Usage(format!(
                "--profile {name:?}: must be smoke, quick or paper (or give --config FILE)"
            ))),
        }
    }

    /// Simulations of the datasets in all (Fig. 17's study adds
    /// [`Profile::fig17_simulations`]).
    pub fn simulations(&self) -> u64 {
        self.speeds_kmh.len() as u64 * (self.runs.sc1 + self.runs.sc2 + self.runs.sc3)
    }

    /// Simulations of Fig. 17's study: three cases at each speed.
    pub fn fig17_simulations(&self) -> u64 {
        (self.speeds_kmh.len() * 3 * self.fig17_runs) as u64
    }

    /// Checks every field (the setup is checked with the scenarios).
    pub fn validate(&self) -> Result<(), StudyError> {
        let bad = |field: &str, value: String, allowed: &str| {
            Err(StudyError::Usage(format!(
                "profile `{field}` = {value}: must be {allowed}"
            )))
        };
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return bad(
                "name",
                format!("{:?}", self.name),
                "letters, digits, - or _",
            );
        }
        for (field, speeds, most) in [
            ("speeds_kmh", &self.speeds_kmh, 8),
            ("sweep_speeds_kmh", &self.sweep_speeds_kmh, 16),
        ] {
            if speeds.is_empty() || speeds.len() > most {
                return bad(field, format!("{speeds:?}"), &format!("1 to {most} speeds"));
            }
            for (i, &v) in speeds.iter().enumerate() {
                if !(v > 0.0 && v <= 500.0) {
                    return bad(field, v.to_string(), "in (0, 500] km/h");
                }
                if speeds[..i].contains(&v) {
                    return bad(field, v.to_string(), "listed once");
                }
            }
        }
        if !(2..=20).contains(&self.folds) {
            return bad("folds", self.folds.to_string(), "2 to 20");
        }
        let max = panhead_datasets::dataset::MAX_COUNT;
        for (field, n, least) in [
            ("runs.sc1", self.runs.sc1, self.folds as u64),
            ("runs.sc2", self.runs.sc2, 1),
            ("runs.sc3", self.runs.sc3, 1),
        ] {
            if n < least || n > max {
                return bad(field, n.to_string(), &format!("{least} to {max}"));
            }
        }
        for (field, n) in [
            ("models.regression", self.models.regression),
            ("models.classification", self.models.classification),
            ("models.arm_lateral", self.models.arm_lateral),
        ] {
            if !(1..=10_000).contains(&n) {
                return bad(field, n.to_string(), "1 to 10000");
            }
        }
        if !(2..=1000).contains(&self.fig17_runs) {
            return bad("fig17_runs", self.fig17_runs.to_string(), "2 to 1000");
        }
        if !(1..=100).contains(&self.importance_repeats) {
            return bad(
                "importance_repeats",
                self.importance_repeats.to_string(),
                "1 to 100",
            );
        }
        // The conditions as the scenarios will take them, before any run.
        let scenario = self.scenario("sc1");
        scenario
            .validate()
            .map_err(|e| StudyError::Usage(format!("profile `conditions` or `setup`: {e}")))?;
        Ok(())
    }

    /// The preset scenario `name` (`sc1`, `sc2`, `sc3`) as this profile runs it: its
    /// setup and its recording conditions.
    pub fn scenario(&self, name: &str) -> Scenario {
        let mut scenario = Scenario::preset(name).expect("a preset");
        scenario.setup = self.setup.clone();
        self.conditions.apply(&mut scenario);
        scenario
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recording_conditions_reach_every_scenario_and_are_checked() {
        // The paper's conditions are left out of the file, so stored profiles keep their
        // bytes.
        let plain = serde_json::to_string(&Profile::quick()).unwrap();
        assert!(!plain.contains("conditions"));
        let p: Profile = toml::from_str(
            "name = \"mixed\"\n[conditions]\nstrip_mass_scatter = 0.2\n\
             speed_variation = { shape = \"ramp\", change = 0.2 }\n\
             [conditions.sensors]\ngain_error = 0.05\nnoise_rms = 0.1\n",
        )
        .unwrap();
        p.validate().unwrap();
        for sc in ["sc1", "sc2", "sc3"] {
            let s = p.scenario(sc);
            let preset = Scenario::preset(sc).unwrap();
            assert_eq!(s.strip_mass_scatter, 0.2);
            assert_eq!(s.sensors.gain_error, 0.05);
            assert!(!s.speed_variation.is_none());
            assert_eq!(s.disturbed_arms, preset.disturbed_arms, "{sc}");
        }
        assert!(serde_json::to_string(&p).unwrap().contains("conditions"));
        let mut bad = p.clone();
        bad.conditions.strip_mass_scatter = 0.7;
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("strip_mass_scatter"), "{e}");
        assert!(toml::from_str::<Profile>("[conditions]\nwear = 1\n").is_err());
    }

    #[test]
    fn the_documented_profiles_parse_and_validate() {
        // docs/robustness.md and docs/reproduce.md run these files as they stand.
        let files = [
            include_str!("../../../../docs/examples/quick_offset.toml"),
            include_str!("../../../../docs/examples/quick_realistic.toml"),
            include_str!("../../../../docs/examples/quick_realistic_braking.toml"),
            include_str!("../../../../docs/examples/robustness_300.toml"),
            include_str!("../../../../docs/examples/robustness_300_mass.toml"),
            include_str!("../../../../docs/examples/robustness_100_mass.toml"),
            include_str!("../../../../docs/examples/robustness_quick_mass.toml"),
        ];
        for text in files {
            let p: Profile = toml::from_str(text).unwrap();
            p.validate().unwrap();
        }
        let quick: Profile = toml::from_str(files[6]).unwrap();
        assert_eq!(quick.runs, Profile::quick().runs);
        assert_eq!(quick.folds, Profile::quick().folds);
        assert_eq!(
            quick.setup.table3_mass_exponents.as_ref().map(Vec::len),
            Some(3)
        );
    }
}
