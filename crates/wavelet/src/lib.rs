//! # panhead-wavelet
//!
//! The signal stage of the stagger method (paper Section 3.2): Morlet continuous wavelet
//! transform, wavelet power, scale-averaged wavelet power (SAWP), moving windows in the
//! distance domain, `Rt_stag` and the PSD of wavelet power. Nothing here knows about
//! mechanics: inputs are sampled signals and positions.
//!
//! ## Conventions (Torrence & Compo 1998)
//! - Morlet with ω₀ = 6; FFT method: the signal's mean is removed, it is zero padded
//!   ([`Padding`]), and `W(s, t) = IFFT[x̂(ω)·ψ̂*(sω)]` with the daughter
//!   `ψ̂(sω) = √(2πs/δt)·π^(−1/4)·exp(−(sω−6)²/2)·H(ω)`, `H` the Heaviside step. The IFFT
//!   includes the `1/N` factor, so `W` carries the signal's units.
//! - Scales `s_j = s₀·2^(j·δj)`, `s₀ = 1/(λ·f_max)`, while `1/(λ·s_j) ≥ f_min`, with
//!   `λ = 4π/(6 + √38)` ([`ScaleBand`]; default the paper's 5–50 Hz, δj = 1/12, 40
//!   scales; the study takes its band from the strip's modes, `panhead_datasets::DEFAULT_BAND`).
//! - SAWP (T&C Eq. 24): `(δj·δt/C_δ)·Σ_j |W(s_j,t)|²/s_j`, `C_δ = 0.776`. A unit sine
//!   inside the band gives about 0.988·A²/2.
//! - Distance domain: windows of 5 m every 1.25 m (75 % overlap) from the start of the
//!   measured section, partial last window dropped, window value = mean ([`MovingWindow`]);
//!   `Rt_stag = log10(SAWP_right/SAWP_left)` ([`rt_stag`]).
//!
//! ## Example
//! ```
//! use panhead_wavelet::{MorletCwt, Padding, ScaleBand};
//!
//! # fn main() -> Result<(), panhead_wavelet::WaveletError> {
//! let dt = 0.25e-3;
//! let x: Vec<f64> = (0..8000).map(|i| (std::f64::consts::TAU * 20.0 * i as f64 * dt).sin()).collect();
//! let mut cwt = MorletCwt::new(x.len(), dt, &ScaleBand::default(), Padding::Minimal)?;
//! let sawp = cwt.sawp(&x)?;
//! // Away from the edges, a unit sine at 20 Hz gives about 0.988·1/2.
//! assert!((sawp[4000] - 0.494).abs() < 0.01);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

pub mod cwt;
mod error;
pub mod morlet;
pub mod psd;
pub mod scales;
pub mod window;

pub use cwt::{MorletCwt, Padding};
pub use error::WaveletError;
pub use psd::{periodogram, welch, Spectrum};
pub use rustfft::num_complex::Complex;
pub use scales::ScaleBand;
pub use window::{rt_stag, MovingWindow, Windowed};
