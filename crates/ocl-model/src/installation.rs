//! Installation randomness: mast heights, dropper lengths, steady-arm lateral positions
//! and contact-wire wear, each drawn from an explicit seed.
//!
//! Every category draws from its own ChaCha8 stream of the same seed, so adding masts
//! does not change the dropper draws, and results never depend on threads or platform.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::config::{check_finite, check_min};
use crate::OclError;

/// Standard deviations of the installation deviations (paper Section 4.2) and the wear model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InstallationConfig {
    /// σ of the mast (MW support) height (m); paper: 0.02.
    pub mast_height_std: f64,
    /// σ of each dropper's length (m); paper: 0.0066.
    pub dropper_length_std: f64,
    /// σ of each steady arm's lateral position, as a fraction of the stagger amplitude; paper: 0.1.
    pub steady_arm_lateral_std_ratio: f64,
    /// Contact-wire wear profile.
    pub wear: WearConfig,
}

/// Contact-wire wear as a random irregularity with a power-law PSD.
///
/// The paper takes its wear PSD from Collina et al. and tunes its amplitude so that wear
/// does not surpass 3 mm; the PSD's form is not given there, so a power law is used: the
/// profile is the sum of `components` cosines at spatial frequencies `k` evenly spread
/// between `1/max_wavelength` and `1/min_wavelength` (cycles/m), amplitudes
/// `√(2·S(k)·Δk)` for the one-sided PSD `S(k) = A·k^(−exponent)` and uniform random phases
/// (the spectral representation used for track and wire irregularities). `A` is fixed by
/// `rms_depth` (the PSD's integral over the band is `rms_depth²`), the same for every
/// draw, so draws differ in depth as real wires do. Depth is measured from the least worn
/// point of the line (each draw is shifted so its minimum is 0) and never surpasses
/// `max_depth` (deeper points are clipped). The default RMS, 0.4 mm, is the paper's tuning
/// "not surpassing 3 mm" made explicit: a 770 m line's peak-to-peak wear is about 5.8 RMS
/// (median; 6.9 at the 99th percentile), so 2.3 mm typically and above 3 mm (clipped) in
/// about one line of a hundred.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WearConfig {
    /// Largest wear depth (m), ≥ 0; paper: 0.003 ("not surpassing 3 mm"). Zero disables
    /// wear.
    pub max_depth: f64,
    /// Root mean square of the irregularity (m), ≥ 0: sets the PSD's amplitude. Zero
    /// disables wear.
    pub rms_depth: f64,
    /// PSD exponent `n` in `S(k) = k^(−n)`, ≥ 0.
    pub exponent: f64,
    /// Shortest wavelength (m), > 0.
    pub min_wavelength: f64,
    /// Longest wavelength (m), > `min_wavelength`.
    pub max_wavelength: f64,
    /// Number of harmonic components, ≥ 1.
    pub components: usize,
    /// Sampling step of the stored profile (m), > 0.
    pub spacing: f64,
}

impl Default for InstallationConfig {
    fn default() -> Self {
        Self {
            mast_height_std: 0.02,
            dropper_length_std: 0.0066,
            steady_arm_lateral_std_ratio: 0.1,
            wear: WearConfig::default(),
        }
    }
}

impl Default for WearConfig {
    fn default() -> Self {
        Self {
            max_depth: 0.003,
            rms_depth: 0.0004,
            exponent: 2.0,
            min_wavelength: 1.0,
            max_wavelength: 110.0,
            components: 256,
            spacing: 0.05,
        }
    }
}

impl InstallationConfig {
    /// No randomness at all (every σ and the wear zero).
    pub fn none() -> Self {
        Self {
            mast_height_std: 0.0,
            dropper_length_std: 0.0,
            steady_arm_lateral_std_ratio: 0.0,
            wear: WearConfig {
                max_depth: 0.0,
                ..WearConfig::default()
            },
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), OclError> {
        check_min(
            "installation.mast_height_std",
            self.mast_height_std,
            0.0,
            true,
        )?;
        check_min(
            "installation.dropper_length_std",
            self.dropper_length_std,
            0.0,
            true,
        )?;
        check_min(
            "installation.steady_arm_lateral_std_ratio",
            self.steady_arm_lateral_std_ratio,
            0.0,
            true,
        )?;
        let w = &self.wear;
        check_min("installation.wear.max_depth", w.max_depth, 0.0, true)?;
        check_min("installation.wear.rms_depth", w.rms_depth, 0.0, true)?;
        check_min("installation.wear.exponent", w.exponent, 0.0, true)?;
        check_min(
            "installation.wear.min_wavelength",
            w.min_wavelength,
            0.0,
            false,
        )?;
        check_min(
            "installation.wear.max_wavelength",
            w.max_wavelength,
            w.min_wavelength,
            false,
        )?;
        check_min("installation.wear.spacing", w.spacing, 0.0, false)?;
        if w.components == 0 {
            return Err(OclError::InvalidParameter {
                field: "installation.wear.components".into(),
                value: 0.0,
                allowed: "an integer ≥ 1".into(),
            });
        }
        Ok(())
    }
}

/// What is being drawn, for the counts of a given line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineCounts {
    /// Intermediate supports (masts with a steady arm): `spans − 1`.
    pub steady_arms: usize,
    /// Droppers.
    pub droppers: usize,
    /// Length of the line (m).
    pub length: f64,
}

/// One draw of the installation deviations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstallationSample {
    /// Height deviation of each intermediate mast's MW support (m, up).
    pub mast_height_offsets: Vec<f64>,
    /// Length deviation of each dropper (m, longer is positive).
    pub dropper_length_offsets: Vec<f64>,
    /// Lateral deviation of each steady arm (m), in the stagger's convention.
    pub steady_arm_lateral_offsets: Vec<f64>,
    /// Contact-wire wear along the line.
    pub wear: WearProfile,
}

/// Wear depth of the CW along the line, sampled evenly from x = 0.
///
/// A worn wire is thinner: its contact surface sits `depth` higher than the unworn one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WearProfile {
    /// Sampling step (m).
    pub spacing: f64,
    /// Wear depth (m, ≥ 0) at x = i·spacing.
    pub depth: Vec<f64>,
}

impl WearProfile {
    /// Wear depth at `x` (m), linearly interpolated, constant beyond the ends.
    pub fn depth_at(&self, x: f64) -> f64 {
        if self.depth.is_empty() {
            return 0.0;
        }
        let s = (x / self.spacing).max(0.0);
        let i = (s.floor() as usize).min(self.depth.len() - 1);
        if i + 1 >= self.depth.len() {
            return self.depth[i];
        }
        let t = s - i as f64;
        self.depth[i] * (1.0 - t) + self.depth[i + 1] * t
    }

    /// Draws a profile over `[0, length]` from `config` with its own seeded stream.
    pub fn draw(config: &WearConfig, length: f64, seed: u64) -> Self {
        let samples = (length / config.spacing).ceil() as usize + 1;
        if config.max_depth == 0.0 || config.rms_depth == 0.0 {
            return Self {
                spacing: config.spacing,
                depth: vec![0.0; samples],
            };
        }
        let mut rng = stream(seed, 3);
        let (k0, k1) = (1.0 / config.max_wavelength, 1.0 / config.min_wavelength);
        let dk = (k1 - k0) / config.components as f64;
        let ks: Vec<f64> = (0..config.components)
            .map(|i| k0 + (i as f64 + 0.5) * dk)
            .collect();
        // S(k) = A·k^-n with Σ S(k)·Δk = rms², the variance of the sum of cosines.
        let a = config.rms_depth.powi(2)
            / ks.iter()
                .map(|k| k.powf(-config.exponent) * dk)
                .sum::<f64>();
        let harmonics: Vec<(f64, f64, f64)> = ks
            .iter()
            .map(|&k| {
                let amp = (2.0 * a * k.powf(-config.exponent) * dk).sqrt();
                let phase = rng.gen::<f64>() * std::f64::consts::TAU;
                (std::f64::consts::TAU * k, amp, phase)
            })
            .collect();
        let raw = cosine_sum(&harmonics, config.spacing, samples);
        let lo = raw.iter().copied().fold(f64::INFINITY, f64::min);
        Self {
            spacing: config.spacing,
            depth: raw.iter().map(|v| (v - lo).min(config.max_depth)).collect(),
        }
    }
}

/// `Σ a·cos(w·x_j + p)` over `harmonics` `(w, a, p)` at `x_j = j·spacing`, `j < samples`.
///
/// Each harmonic's cosines along the samples come by the recurrence
/// `cos((j+1)θ + p) = 2·cos θ·cos(jθ + p) − cos((j−1)θ + p)`, started afresh from two
/// exact cosines every `ANCHOR` samples, so its rounding stays near 1e-14 (a cosine per
/// sample and harmonic took a tenth of a study's time).
fn cosine_sum(harmonics: &[(f64, f64, f64)], spacing: f64, samples: usize) -> Vec<f64> {
    const ANCHOR: usize = 64;
    let mut raw = vec![0.0; samples];
    for &(w, a, p) in harmonics {
        let two_cos = 2.0 * (w * spacing).cos();
        for (b, block) in raw.chunks_mut(ANCHOR).enumerate() {
            let at = |j: usize| (w * ((b * ANCHOR + j) as f64 * spacing) + p).cos();
            let (mut c0, mut c1) = (at(0), at(1));
            for (k, r) in block.iter_mut().enumerate() {
                let c = match k {
                    0 => c0,
                    1 => c1,
                    _ => {
                        let c2 = two_cos.mul_add(c1, -c0);
                        (c0, c1) = (c1, c2);
                        c2
                    }
                };
                *r += a * c;
            }
        }
    }
    raw
}

fn stream(seed: u64, id: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(id);
    rng
}

fn normals(seed: u64, id: u64, n: usize, std: f64) -> Vec<f64> {
    let mut rng = stream(seed, id);
    let unit = Normal::new(0.0, 1.0).expect("unit normal");
    (0..n).map(|_| std * unit.sample(&mut rng)).collect()
}

impl InstallationSample {
    /// Draws every deviation for a line with `counts`, a stagger amplitude (m) and a seed.
    pub fn draw(
        config: &InstallationConfig,
        counts: LineCounts,
        stagger_amplitude: f64,
        seed: u64,
    ) -> Result<Self, OclError> {
        config.validate()?;
        check_min("stagger_amplitude", stagger_amplitude, 0.0, true)?;
        check_min("length", counts.length, 0.0, false)?;
        Ok(Self {
            mast_height_offsets: normals(seed, 0, counts.steady_arms, config.mast_height_std),
            dropper_length_offsets: normals(seed, 1, counts.droppers, config.dropper_length_std),
            steady_arm_lateral_offsets: normals(
                seed,
                2,
                counts.steady_arms,
                config.steady_arm_lateral_std_ratio * stagger_amplitude,
            ),
            wear: WearProfile::draw(&config.wear, counts.length, seed),
        })
    }

    /// A sample without any deviation.
    pub fn nominal(counts: LineCounts) -> Self {
        Self::draw(&InstallationConfig::none(), counts, 0.0, 0).expect("valid nominal config")
    }

    /// Checks that the sample holds one deviation per steady arm and per dropper, and
    /// names the list that does not.
    pub fn check_sizes(&self, steady_arms: usize, droppers: usize) -> Result<(), OclError> {
        for (field, found, expected) in [
            (
                "mast_height_offsets",
                self.mast_height_offsets.len(),
                steady_arms,
            ),
            (
                "dropper_length_offsets",
                self.dropper_length_offsets.len(),
                droppers,
            ),
        ] {
            if found != expected {
                return Err(OclError::WrongLength {
                    field: field.into(),
                    found,
                    expected,
                });
            }
        }
        for (field, v) in self
            .mast_height_offsets
            .iter()
            .map(|v| ("mast_height_offsets", v))
            .chain(
                self.dropper_length_offsets
                    .iter()
                    .map(|v| ("dropper_length_offsets", v)),
            )
        {
            check_finite(field, *v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod cosine_tests {
    #[test]
    fn the_recurrence_gives_the_cosines() {
        // The wear's band: wavelengths 1 to 110 m on a 5 cm grid over 770 m.
        let h: Vec<(f64, f64, f64)> = (0..256)
            .map(|i| {
                let k = 1.0 / 110.0 + (i as f64 + 0.5) * (1.0 - 1.0 / 110.0) / 256.0;
                (
                    std::f64::consts::TAU * k,
                    1e-4 / (1.0 + i as f64),
                    0.37 * i as f64,
                )
            })
            .collect();
        let n = 15_401;
        let fast = super::cosine_sum(&h, 0.05, n);
        let worst = (0..n)
            .map(|j| {
                let x = j as f64 * 0.05;
                let direct: f64 = h.iter().map(|(w, a, p)| a * (w * x + p).cos()).sum();
                (direct - fast[j]).abs()
            })
            .fold(0.0, f64::max);
        // Against amplitudes summing to 6e-4 m: 2e-16 m measured.
        assert!(worst < 1e-15, "largest difference {worst:e} m");
    }
}
