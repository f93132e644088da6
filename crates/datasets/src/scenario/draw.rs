//! The seeded draw of one simulation of a scenario: its seed, speed, stagger, disturbed
//! steady arms, strip mass and installation randomness, each from its own stream.

use panhead_interaction_solver::SpeedProfile;
use panhead_ocl_model::{InstallationSample, LineCounts, SteadyArmOffset};
use panhead_sensor::SensorModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use super::{is_one, is_zero, one, Scenario, StaggerDraw};
use crate::error::DatasetError;

/// The seed of simulation `index` of a dataset: FNV-1a over the dataset seed, the
/// scenario name, the nominal speed's bits and the index, finished by SplitMix64. Stable
/// across platforms and releases.
pub fn simulation_seed(dataset_seed: u64, scenario: &str, speed_kmh: f64, index: u64) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for b in bytes {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(&dataset_seed.to_le_bytes());
    eat(scenario.as_bytes());
    eat(&[0xff]);
    eat(&speed_kmh.to_bits().to_le_bytes());
    eat(&index.to_le_bytes());
    let mut z = h.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// What one simulation is run under: its place in the dataset, seed, speed, nominal
/// stagger and disturbed steady arms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Conditions {
    /// Index in its dataset.
    pub index: u64,
    /// Its seed ([`simulation_seed`]).
    pub seed: u64,
    /// Speed (km/h): the run's constant speed, or the centre of its profile.
    pub speed_kmh: f64,
    /// The speed along the run when it varies (absent at constant speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_profile: Option<SpeedProfile>,
    /// Nominal stagger amplitude (m).
    pub st_amp: f64,
    /// Nominal stagger centre (m).
    pub st_ct: f64,
    /// Disturbed steady arms (support index, extra offset in m), by support.
    pub disturbed: Vec<SteadyArmOffset>,
    /// The strips' mass against the setup's pantograph (1: nominal; left out of records
    /// then, so they keep their bytes).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub strip_mass_factor: f64,
    /// The strips' right/left graphite asymmetry (`StripConfig::graphite_asymmetry`; 0:
    /// symmetric, left out of records then).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub strip_asymmetry: f64,
}

/// One simulation's draw: its conditions and the installation randomness.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationDraw {
    /// Speed, stagger, disturbed arms.
    pub conditions: Conditions,
    /// Mast heights, dropper lengths, steady-arm lateral offsets and wear.
    pub installation: InstallationSample,
    /// The sensors that record the run (their errors are drawn from the run's seed,
    /// streams [`crate::process::SENSOR_STREAM`] on).
    pub sensors: SensorModel,
}

fn stream(seed: u64, id: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(id);
    rng
}

// Streams of a simulation's seed: the installation uses 0–3 (ocl-model), these follow.
const SPEED_STREAM: u64 = 16;
const STAGGER_STREAM: u64 = 17;
const DISTURB_STREAM: u64 = 18;
const MASS_STREAM: u64 = 19;
const ASYMMETRY_STREAM: u64 = 20;
const SPEED_VARIATION_STREAM: u64 = 21;
// The sensors draw from streams 32 on (`process::SENSOR_STREAM`).

impl Scenario {
    /// Draws simulation `index` of a dataset at nominal speed `speed_kmh` on a line with
    /// `counts` ([`StudySetup::counts`](crate::StudySetup::counts) of [`Scenario::setup`]).
    pub fn draw(
        &self,
        dataset_seed: u64,
        speed_kmh: f64,
        index: u64,
        counts: LineCounts,
    ) -> Result<SimulationDraw, DatasetError> {
        let seed = simulation_seed(dataset_seed, &self.name, speed_kmh, index);
        let unit = Normal::new(0.0, 1.0).expect("unit normal");
        let speed = speed_kmh + self.speed_std_kmh * unit.sample(&mut stream(seed, SPEED_STREAM));
        let mut rng = stream(seed, STAGGER_STREAM);
        let (st_amp, st_ct) = match &self.stagger {
            StaggerDraw::Limited {
                centre_max,
                lateral_limit,
            } => {
                let ct = centre_max * (2.0 * rng.gen::<f64>() - 1.0);
                (rng.gen::<f64>() * (lateral_limit - ct.abs()), ct)
            }
            StaggerDraw::Independent { amplitude, centre } => (
                amplitude[0] + rng.gen::<f64>() * (amplitude[1] - amplitude[0]),
                centre[0] + rng.gen::<f64>() * (centre[1] - centre[0]),
            ),
        };
        let arms = counts.steady_arms;
        if self.disturbed_arms > arms {
            return Err(DatasetError::InvalidParameter {
                field: "disturbed_arms".into(),
                value: self.disturbed_arms as f64,
                allowed: format!("at most the line's {arms} steady arms"),
            });
        }
        // Which arms: a partial Fisher–Yates shuffle; sign and magnitude per arm.
        let mut rng = stream(seed, DISTURB_STREAM);
        let mut pool: Vec<usize> = (1..=arms).collect();
        let mut disturbed = Vec::with_capacity(self.disturbed_arms);
        for k in 0..self.disturbed_arms {
            let j = rng.gen_range(k..pool.len());
            pool.swap(k, j);
            let sign = if rng.gen::<bool>() { 1.0 } else { -1.0 };
            let magnitude = self.disturbance_mean + self.disturbance_std * unit.sample(&mut rng);
            disturbed.push(SteadyArmOffset {
                support: pool[k],
                offset: sign * magnitude,
            });
        }
        disturbed.sort_by_key(|d| d.support);
        let installation = InstallationSample::draw(&self.installation, counts, st_amp, seed)?;
        let u: f64 = stream(seed, MASS_STREAM).gen();
        let strip_mass_factor = 1.0 + self.strip_mass_scatter * (2.0 * u - 1.0);
        let strip_asymmetry = if self.strip_asymmetry_scatter == 0.0 {
            0.0
        } else {
            let u: f64 = stream(seed, ASYMMETRY_STREAM).gen();
            self.strip_asymmetry_scatter * (2.0 * u - 1.0)
        };
        Ok(SimulationDraw {
            conditions: Conditions {
                index,
                seed,
                speed_kmh: speed,
                speed_profile: self
                    .speed_variation
                    .for_run(stream(seed, SPEED_VARIATION_STREAM).gen())
                    .profile(speed, counts.length),
                st_amp,
                st_ct,
                disturbed,
                strip_mass_factor,
                strip_asymmetry,
            },
            installation,
            sensors: self.sensors,
        })
    }
}
