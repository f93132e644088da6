//! The Morlet CWT by the FFT method (Torrence & Compo 1998, Section 3).
//!
//! Plan once with [`MorletCwt::new`] for a signal length, a sampling step and a band;
//! the plan holds the FFTs and every buffer, so transforming many signals of that length
//! allocates nothing.

use std::sync::Arc;

use ndarray::{Array2, ArrayView1, ArrayViewMut1};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use crate::error::{check_finite, check_min, WaveletError};
use crate::morlet::{daughter_ft, fourier_factor, C_DELTA, E_FOLDING};
use crate::scales::ScaleBand;

/// How much zero padding to add before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Padding {
    /// Torrence & Compo's rule: pad to `2^(⌊log₂N + 0.4999⌋ + 1)`.
    TorrenceCompo,
    /// Enough zeros for the largest scale's wavelet to fall below 10⁻¹³ of its peak
    /// (7.75 scales), rounded up to a length with factors 2, 3, 5 and 7 only. Equal to
    /// the T&C result within rounding, and about half the work.
    #[default]
    Minimal,
}

/// Wavelet support kept by [`Padding::Minimal`], in scales: `exp(−η²/2) < 10⁻¹³`.
const SUPPORT: f64 = 7.75;

/// Daughter spectra are kept where `exp(−x²/2) > 10⁻¹⁸`, `x = sω − ω₀`.
const GAUSS_CUT: f64 = 9.1;

fn smooth_length(min: usize) -> usize {
    (min..)
        .find(|&n| {
            let mut m = n;
            for p in [2, 3, 5, 7] {
                while m % p == 0 {
                    m /= p;
                }
            }
            m == 1
        })
        .expect("a 7-smooth number exists above any bound")
}

/// An inverse and a forward FFT of one length.
type FftPair = (Arc<dyn Fft<f64>>, Arc<dyn Fft<f64>>);

/// Largest padded transform length (samples): two buffers of 16-byte complex samples, about
/// 2 GB.
pub const MAX_PADDED: usize = 1 << 26;

/// A planned Morlet CWT for signals of one length and sampling step.
pub struct MorletCwt {
    n: usize,
    dt: f64,
    dj: f64,
    scales: Vec<f64>,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    spectrum: Vec<Complex<f64>>,
    work: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    /// Per scale: first bin and the daughter wavelet values from there on (already scaled
    /// by 1/N_pad for the inverse FFT).
    daughters: Vec<(usize, Vec<f64>)>,
    /// Per scale: the short FFT pair of the band-limited SAWP path (see `sawp_inplace`).
    short: Vec<FftPair>,
    band_buf: Vec<Complex<f64>>,
}

impl std::fmt::Debug for MorletCwt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MorletCwt")
            .field("n", &self.n)
            .field("dt", &self.dt)
            .field("padded", &self.spectrum.len())
            .field("scales", &self.scales.len())
            .finish()
    }
}

impl MorletCwt {
    /// Plans the transform of signals with `n` samples every `dt` seconds over `band`.
    pub fn new(
        n: usize,
        dt: f64,
        band: &ScaleBand,
        padding: Padding,
    ) -> Result<Self, WaveletError> {
        check_min("dt", dt, 0.0, false)?;
        if n < 2 {
            return Err(WaveletError::InvalidParameter {
                field: "signal length".into(),
                value: n as f64,
                allowed: "at least 2 samples".into(),
            });
        }
        let scales = band.scales()?;
        if 1.0 / (fourier_factor() * scales[0]) > 0.5 / dt {
            return Err(WaveletError::InvalidParameter {
                field: "fmax".into(),
                value: band.fmax,
                allowed: format!("at most the Nyquist frequency {} Hz", 0.5 / dt),
            });
        }
        let smax = scales[scales.len() - 1];
        let period = fourier_factor() * smax;
        if period > n as f64 * dt {
            return Err(WaveletError::InvalidParameter {
                field: "fmin".into(),
                value: band.fmin,
                allowed: format!(
                    "a band whose longest period ({period:.4} s) fits in the signal ({} samples of {dt} s = {} s)",
                    n,
                    n as f64 * dt
                ),
            });
        }
        // Bound memory before spending it: two padded complex buffers of 16 bytes a sample.
        let wanted = match padding {
            Padding::TorrenceCompo => 2f64.powf(((n as f64).log2() + 0.4999).floor() + 1.0),
            Padding::Minimal => n as f64 + (SUPPORT * smax / dt).ceil(),
        };
        if !(wanted <= MAX_PADDED as f64) {
            return Err(WaveletError::InvalidParameter {
                field: "dt".into(),
                value: dt,
                allowed: format!(
                    "such that the padded transform fits in {MAX_PADDED} samples ({} MB); this one needs {wanted:.3e} samples (about {:.0} MB)",
                    32 * MAX_PADDED / 1_000_000,
                    32.0 * wanted / 1e6
                ),
            });
        }
        let padded = match padding {
            Padding::TorrenceCompo => 1usize << (((n as f64).log2() + 0.4999).floor() as u32 + 1),
            Padding::Minimal => smooth_length(wanted as usize),
        };
        let mut planner = FftPlanner::new();
        let fwd = planner.plan_fft_forward(padded);
        let inv = planner.plan_fft_inverse(padded);
        let domega = 2.0 * std::f64::consts::PI / (padded as f64 * dt);
        let norm = 1.0 / padded as f64;
        // Bins where the Gaussian exceeds 1e-18 of its peak are kept: exp(−x²/2), x < 9.1.
        let daughters: Vec<(usize, Vec<f64>)> = scales
            .iter()
            .map(|&s| {
                let lo = (((crate::morlet::OMEGA0 - GAUSS_CUT) / s / domega)
                    .floor()
                    .max(1.0)) as usize;
                let hi = (((crate::morlet::OMEGA0 + GAUSS_CUT) / s / domega).ceil() as usize)
                    .min(padded / 2);
                let values = (lo..=hi)
                    .map(|k| norm * daughter_ft(s, k as f64 * domega, dt))
                    .collect();
                (lo, values)
            })
            .collect();
        let mut scratch_len = fwd
            .get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len());
        let mut band_len = 0;
        let short = daughters
            .iter()
            .map(|(_, v)| {
                let l = smooth_length(2 * v.len());
                band_len = band_len.max(l);
                let pair = (planner.plan_fft_inverse(l), planner.plan_fft_forward(l));
                scratch_len = scratch_len
                    .max(pair.0.get_inplace_scratch_len())
                    .max(pair.1.get_inplace_scratch_len());
                pair
            })
            .collect();
        Ok(Self {
            n,
            dt,
            dj: band.dj,
            scales,
            fwd,
            inv,
            spectrum: vec![Complex::default(); padded],
            work: vec![Complex::default(); padded],
            scratch: vec![Complex::default(); scratch_len],
            daughters,
            short,
            band_buf: vec![Complex::default(); band_len],
        })
    }

    /// Signal length the plan expects.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the plan is for empty signals (never: at least 2 samples).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Padded FFT length.
    pub fn padded_len(&self) -> usize {
        self.spectrum.len()
    }

    /// The scales (s), increasing.
    pub fn scales(&self) -> &[f64] {
        &self.scales
    }

    /// The scales' Fourier frequencies (Hz), decreasing.
    pub fn frequencies(&self) -> Vec<f64> {
        let l = fourier_factor();
        self.scales.iter().map(|s| 1.0 / (l * s)).collect()
    }

    /// FFT of the mean-removed, zero-padded signal into `self.spectrum`.
    fn load(&mut self, x: &[f64]) -> Result<(), WaveletError> {
        if x.len() != self.n {
            return Err(WaveletError::LengthMismatch {
                field: "signal".into(),
                found: x.len(),
                expected: self.n,
            });
        }
        check_finite("signal", x)?;
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        for (c, v) in self.spectrum.iter_mut().zip(x) {
            *c = Complex::new(v - mean, 0.0);
        }
        self.spectrum[x.len()..].fill(Complex::default());
        self.fwd
            .process_with_scratch(&mut self.spectrum, &mut self.scratch);
        Ok(())
    }

    /// `W(s_j, ·)` into `self.work` (full padded length; the first `n` samples matter).
    fn scale_inplace(&mut self, j: usize) {
        let (lo, values) = &self.daughters[j];
        self.work.fill(Complex::default());
        for (k, v) in values.iter().enumerate() {
            self.work[lo + k] = self.spectrum[lo + k] * *v;
        }
        self.inv
            .process_with_scratch(&mut self.work, &mut self.scratch);
    }

    /// The wavelet transform `W[j][t]` (one row per scale, `n` columns) into `out`.
    pub fn transform_inplace(
        &mut self,
        x: &[f64],
        out: &mut [Vec<Complex<f64>>],
    ) -> Result<(), WaveletError> {
        if out.len() != self.scales.len() {
            return Err(WaveletError::LengthMismatch {
                field: "output rows".into(),
                found: out.len(),
                expected: self.scales.len(),
            });
        }
        self.load(x)?;
        for (j, row) in out.iter_mut().enumerate() {
            self.scale_inplace(j);
            row.clear();
            row.extend_from_slice(&self.work[..self.n]);
        }
        Ok(())
    }

    /// The wavelet transform, allocating.
    pub fn transform(&mut self, x: &[f64]) -> Result<Vec<Vec<Complex<f64>>>, WaveletError> {
        let mut out = vec![Vec::new(); self.scales.len()];
        self.transform_inplace(x, &mut out)?;
        Ok(out)
    }

    /// Wavelet power `|W(s_j, t)|²`, one row per scale.
    pub fn power(&mut self, x: &[f64]) -> Result<Vec<Vec<f64>>, WaveletError> {
        self.load(x)?;
        let mut out = Vec::with_capacity(self.scales.len());
        for j in 0..self.scales.len() {
            self.scale_inplace(j);
            out.push(self.work[..self.n].iter().map(|c| c.norm_sqr()).collect());
        }
        Ok(out)
    }

    /// Wavelet power as an ndarray matrix, scales × samples, from a signal view (read in
    /// place when it is contiguous).
    pub fn power_array(&mut self, x: ArrayView1<'_, f64>) -> Result<Array2<f64>, WaveletError> {
        let x = x.as_standard_layout();
        self.load(x.as_slice().expect("standard layout"))?;
        let mut out = Array2::zeros((self.scales.len(), self.n));
        for (j, mut row) in out.rows_mut().into_iter().enumerate() {
            self.scale_inplace(j);
            for (o, c) in row.iter_mut().zip(&self.work[..self.n]) {
                *o = c.norm_sqr();
            }
        }
        Ok(out)
    }

    /// [`Self::sawp_inplace`] between ndarray views (no copy when both are contiguous).
    pub fn sawp_view_inplace(
        &mut self,
        x: ArrayView1<'_, f64>,
        mut out: ArrayViewMut1<'_, f64>,
    ) -> Result<(), WaveletError> {
        let x = x.as_standard_layout();
        let x = x.as_slice().expect("standard layout");
        match out.as_slice_mut() {
            Some(o) => self.sawp_inplace(x, o),
            None => {
                let mut tmp = vec![0.0; out.len()];
                self.sawp_inplace(x, &mut tmp)?;
                out.iter_mut().zip(tmp).for_each(|(o, v)| *o = v);
                Ok(())
            }
        }
    }

    /// Scale-averaged wavelet power (T&C Eq. 24, paper Eq. 20) into `out`:
    /// `SAWP(t) = (δj·δt/C_δ)·Σ_j |W(s_j, t)|²/s_j`, one value per sample.
    ///
    /// Exact and fast: each `W(s_j, ·)` occupies `B_j` frequency bins, so `|W(s_j, ·)|²`
    /// is band-limited to `|k| < B_j` and is determined by `L_j ≥ 2·B_j` samples. Each scale
    /// is therefore evaluated on a short grid (two FFTs of length `L_j`), its power spectrum
    /// accumulated, and one full-length inverse FFT gives the SAWP at every sample. The
    /// result equals [`Self::sawp_direct_inplace`] to rounding.
    pub fn sawp_inplace(&mut self, x: &[f64], out: &mut [f64]) -> Result<(), WaveletError> {
        self.check_out(out)?;
        self.load(x)?;
        let npad = self.spectrum.len();
        self.work.fill(Complex::default());
        for j in 0..self.scales.len() {
            let (lo, values) = &self.daughters[j];
            let (inv, fwd) = &self.short[j];
            let l = inv.len();
            let z = &mut self.band_buf[..l];
            z.fill(Complex::default());
            for (m, v) in values.iter().enumerate() {
                z[m] = self.spectrum[lo + m] * *v;
            }
            inv.process_with_scratch(z, &mut self.scratch);
            for c in z.iter_mut() {
                *c = Complex::new(c.norm_sqr(), 0.0);
            }
            fwd.process_with_scratch(z, &mut self.scratch);
            let w = self.dj * self.dt / (C_DELTA * self.scales[j]) / l as f64;
            let b = values.len();
            self.work[0] += z[0] * w;
            for k in 1..b {
                self.work[k] += z[k] * w;
                self.work[npad - k] += z[l - k] * w;
            }
        }
        self.inv
            .process_with_scratch(&mut self.work, &mut self.scratch);
        for (o, c) in out.iter_mut().zip(&self.work[..self.n]) {
            *o = c.re;
        }
        Ok(())
    }

    /// The same SAWP the straightforward way: one full-length inverse FFT per scale.
    /// Kept as the reference for [`Self::sawp_inplace`].
    pub fn sawp_direct_inplace(&mut self, x: &[f64], out: &mut [f64]) -> Result<(), WaveletError> {
        self.check_out(out)?;
        self.load(x)?;
        out.fill(0.0);
        for j in 0..self.scales.len() {
            self.scale_inplace(j);
            let w = self.dj * self.dt / (C_DELTA * self.scales[j]);
            for (o, c) in out.iter_mut().zip(&self.work[..self.n]) {
                *o += w * c.norm_sqr();
            }
        }
        Ok(())
    }

    fn check_out(&self, out: &[f64]) -> Result<(), WaveletError> {
        if out.len() == self.n {
            Ok(())
        } else {
            Err(WaveletError::LengthMismatch {
                field: "output".into(),
                found: out.len(),
                expected: self.n,
            })
        }
    }

    /// Scale-averaged wavelet power, allocating.
    pub fn sawp(&mut self, x: &[f64]) -> Result<Vec<f64>, WaveletError> {
        let mut out = vec![0.0; self.n];
        self.sawp_inplace(x, &mut out)?;
        Ok(out)
    }

    /// Cone of influence: at each sample, the Fourier period (s) beyond which edge
    /// effects matter, `λ·δt·d/√2` with `d` the distance to the nearer edge in samples
    /// (the e-folding time √2·s reaching the edge; as pycwt computes it).
    pub fn cone_of_influence(&self) -> Vec<f64> {
        let n = self.n as f64;
        let f = fourier_factor() / E_FOLDING;
        (0..self.n)
            .map(|i| f * self.dt * (n / 2.0 - (i as f64 - (n - 1.0) / 2.0).abs()))
            .collect()
    }
}
