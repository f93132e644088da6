//! The dense part of a Newmark step, for `B` runs advanced together ("lanes").
//!
//! Vectors are interleaved, `[f64; B]` per DoF, so every operation works on all runs at
//! once and maps onto SIMD registers. Each lane's state is `(q, ŝ, p̂)` with
//! `ŝ = −2·(K·q − f_const)` and `p̂ = (4/Δt)·M·q̇`, scaled so that the trial right-hand
//! side of a step is a plain sum, `b = p̂ + ŝ + f_n`. The step is three passes over the
//! rows:
//!
//! 1. forward: `b` formed row by row and `L·y = b` solved as it goes;
//! 2. backward: `Lᵀ·δ = y`;
//! 3. update, after the caller added the contact and slack corrections to `δ`:
//!    `q += δ`, `ŝ += −(2/B)·(b − A·M·δ)`, `p̂ = (8/Δt²)·M·δ − p̂` (the caller adds the
//!    sparse forces' share, [`DenseStep::force_share`]).
//!
//! A lane whose run has ended is given `ŝ = p̂ = 0` and no forces: its `b` and `δ` are
//! zero and it stands still, with no per-lane mask in the passes.
//!
//! Why this layout: the passes are bound by the instructions spent per row, so each row
//! does as little as it can and every matrix value serves all lanes. `L`'s rows are
//! pre-scaled by their reciprocal pivot, so both triangular passes use one band (8 values
//! per row for the paper's mesh) and each row's recurrence waits on a single multiply-add:
//! the forward pass keeps the two latest rows in registers, the backward pass the rows
//! still to be finished. `M` is stored as its distinct rows, each as its nonzeros only, plus an
//! index (uniform elements give a few hundred distinct rows on thousands, with at most six
//! nonzeros each). The bandwidth is fixed at compile time, padded up to 7, 15, 31 or 63.

use std::collections::HashMap;
use std::ops::Range;

use panhead_ocl_model::banded::{BandedCholesky, SymBanded};

use crate::error::SolverError;

/// Scalars of the step, from `K_int = A·M + B·K`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepCoefficients {
    /// `4/Δt`.
    pub a2: f64,
    /// `A`.
    pub am: f64,
    /// `1/B`.
    pub inv_b: f64,
    /// `2/Δt`.
    pub two_dt: f64,
}

/// `K_int`'s factor and `M`, laid out for the lane passes.
#[derive(Debug, Clone)]
pub(crate) struct DenseStep {
    n: usize,
    /// Padded half-bandwidth.
    kd: usize,
    /// Row `i`: `L[i][i−kd..i]/L[i][i]`, then `1/L[i][i]` (`kd + 1` values).
    l: Vec<f64>,
    /// Slots per stored row of `M` (its most nonzeros, rounded up to 6, 8, 16, … 128).
    nz: usize,
    /// Distinct rows of `M` as their nonzero entries, `nz` slots each: offset `k` in
    /// `0..2kd+1` of `M[i][i − kd + k]`, padded with zeros at offset `kd`.
    mass_cols: Vec<u8>,
    /// The values of those entries.
    mass_vals: Vec<f64>,
    /// Row `i` of `M` is `mass_rows[mass_index[i]]`.
    mass_index: Vec<u32>,
    /// Update of `ŝ`: `ŝ += cb·b + cm·M·δ`, `cb = −2/B`, `cm = 2·A/B`.
    cb: f64,
    cm: f64,
    /// Update of `p̂`: `p̂ = cp·M·δ − p̂`, `cp = (4/Δt)·(2/Δt)`.
    cp: f64,
}

/// Slots per row of `M` with compiled kernels (beam and bar elements on a line give 5 or 6
/// nonzeros per row).
const MASS_SLOTS: [usize; 6] = [6, 8, 16, 32, 64, 128];

/// Padded bandwidths with compiled kernels.
const BANDWIDTHS: [usize; 4] = [7, 15, 31, 63];

impl DenseStep {
    /// Lays out `factor` (of `K_int`) and `mass` for a step with coefficients `c`.
    pub fn new(
        factor: &BandedCholesky,
        mass: &SymBanded,
        c: StepCoefficients,
    ) -> Result<Self, SolverError> {
        let n = factor.order();
        let kd0 = factor.half_bandwidth().max(mass.half_bandwidth());
        let kd = *BANDWIDTHS
            .iter()
            .find(|&&k| k >= kd0)
            .ok_or(SolverError::InvalidParameter {
                field: "structure half-bandwidth".into(),
                value: kd0 as f64,
                allowed: format!("at most {}", BANDWIDTHS[BANDWIDTHS.len() - 1]),
            })?;
        let (band, dinv) = (factor.lower_band(), factor.reciprocal_pivots());
        let fk = factor.half_bandwidth();
        let w = kd + 1;
        let mut l = vec![0.0; n * w];
        for i in 0..n {
            for j in i.saturating_sub(fk)..i {
                l[i * w + kd - (i - j)] = band[i * (fk + 1) + fk - (i - j)] * dinv[i];
            }
            l[i * w + kd] = dinv[i];
        }
        let rows: Vec<Vec<(u8, f64)>> = (0..n)
            .map(|i| {
                (0..=2 * kd)
                    .filter_map(|k| {
                        let j = (i + k).checked_sub(kd).filter(|&j| j < n)?;
                        let v = mass.get(i, j);
                        (v != 0.0).then_some((k as u8, v))
                    })
                    .collect()
            })
            .collect();
        let most = rows.iter().map(Vec::len).max().unwrap_or(0);
        let nz = *MASS_SLOTS
            .iter()
            .find(|&&s| s >= most)
            .expect("2·63 + 1 ≤ 128");
        let mut seen: HashMap<Vec<(u8, u64)>, u32> = HashMap::new();
        let (mut mass_cols, mut mass_vals) = (Vec::new(), Vec::new());
        let mut mass_index = Vec::with_capacity(n);
        for row in rows {
            let key: Vec<(u8, u64)> = row.iter().map(|&(c, v)| (c, v.to_bits())).collect();
            let next = seen.len() as u32;
            let id = *seen.entry(key).or_insert_with(|| {
                for k in 0..nz {
                    let (c, v) = row.get(k).copied().unwrap_or((kd as u8, 0.0));
                    mass_cols.push(c);
                    mass_vals.push(v);
                }
                next
            });
            mass_index.push(id);
        }
        Ok(Self {
            n,
            kd,
            l,
            nz,
            mass_cols,
            mass_vals,
            mass_index,
            cb: -2.0 * c.inv_b,
            cm: 2.0 * c.am * c.inv_b,
            cp: c.a2 * c.two_dt,
        })
    }

    /// Rows of padding before row 0 of the increment vector (row `i` is at `i + pad`).
    pub fn pad(&self) -> usize {
        self.kd
    }

    /// Length of the padded increment vector: [`Self::pad`] zero rows before row 0 and
    /// `pad + 1` after row `n − 1` (the update pass reads windows of `2·pad + 2` rows).
    pub fn padded_len(&self) -> usize {
        self.n + 2 * self.kd + 1
    }

    /// The state's `ŝ` for a given `s' = K·q − f_const`.
    pub fn scaled_stiffness_term(s: f64) -> f64 {
        -2.0 * s
    }

    /// What a force `f` (N) of the step's right-hand side, at its row, adds to `ŝ` in the
    /// update (each force is counted as `f_{n+1}` in its step and `f_n` in the next).
    pub fn force_share(&self, f: f64) -> f64 {
        self.cb * f
    }

    /// Number of distinct rows of `M` stored.
    #[cfg(test)]
    pub fn distinct_mass_rows(&self) -> usize {
        self.mass_vals.len() / self.nz
    }

    /// Forward pass over `rows`: `y ← L⁻¹·b`, `b = p̂ + ŝ` plus the sparse forces
    /// `sparse` (sorted by row, one entry per row, all in `rows`). `y` is padded as
    /// [`Self::padded_len`] says and zero outside `rows`, so that the solve is that of a
    /// right-hand side zero before `rows`; rows outside are neither read nor written.
    pub fn forward<const B: usize>(
        &self,
        y: &mut [[f64; B]],
        s: &[[f64; B]],
        p: &[[f64; B]],
        sparse: &[(usize, [f64; B])],
        rows: Range<usize>,
    ) {
        match self.kd {
            7 => self.forward_fixed::<B, 7, 8>(y, s, p, sparse, rows),
            15 => self.forward_fixed::<B, 15, 16>(y, s, p, sparse, rows),
            31 => self.forward_fixed::<B, 31, 32>(y, s, p, sparse, rows),
            _ => self.forward_fixed::<B, 63, 64>(y, s, p, sparse, rows),
        }
    }

    /// Backward pass over `rows`: `y ← L⁻ᵀ·y` with `y` taken as zero after `rows` (padded
    /// and zero outside `rows`, as for [`Self::forward`]); rows before `rows` are left
    /// zero.
    pub fn backward<const B: usize>(&self, y: &mut [[f64; B]], rows: Range<usize>) {
        match self.kd {
            7 => self.backward_fixed::<B, 7, 8>(y, rows),
            15 => self.backward_fixed::<B, 15, 16>(y, rows),
            31 => self.backward_fixed::<B, 31, 32>(y, rows),
            _ => self.backward_fixed::<B, 63, 64>(y, rows),
        }
    }

    /// Update pass over `rows`: `q += δ`, `ŝ += −(2/B)·(b − A·M·δ)`,
    /// `p̂ = (8/Δt²)·M·δ − p̂`, with `b = p̂ + ŝ` the dense part of the right-hand side
    /// (the caller adds the sparse forces' share to `ŝ`). `δ` is zero outside `rows`.
    pub fn update<const B: usize>(
        &self,
        delta: &[[f64; B]],
        q: &mut [[f64; B]],
        s: &mut [[f64; B]],
        p: &mut [[f64; B]],
        rows: Range<usize>,
    ) {
        // The mass window is 2·kd + 1 rows rounded up to a power of two.
        match self.kd {
            7 => self.update_window::<B, 16>(delta, q, s, p, rows),
            15 => self.update_window::<B, 32>(delta, q, s, p, rows),
            31 => self.update_window::<B, 64>(delta, q, s, p, rows),
            _ => self.update_window::<B, 128>(delta, q, s, p, rows),
        }
    }

    /// [`Self::update`] for a window of `WIN` rows, with the stored slots per mass row.
    fn update_window<const B: usize, const WIN: usize>(
        &self,
        delta: &[[f64; B]],
        q: &mut [[f64; B]],
        s: &mut [[f64; B]],
        p: &mut [[f64; B]],
        rows: Range<usize>,
    ) {
        match self.nz {
            6 => self.update_fixed::<B, 6, WIN>(delta, q, s, p, rows),
            8 => self.update_fixed::<B, 8, WIN>(delta, q, s, p, rows),
            16 => self.update_fixed::<B, 16, WIN>(delta, q, s, p, rows),
            32 => self.update_fixed::<B, 32, WIN>(delta, q, s, p, rows),
            64 => self.update_fixed::<B, 64, WIN>(delta, q, s, p, rows),
            _ => self.update_fixed::<B, 128, WIN>(delta, q, s, p, rows),
        }
    }

    fn forward_fixed<const B: usize, const KD: usize, const W: usize>(
        &self,
        y: &mut [[f64; B]],
        s: &[[f64; B]],
        p: &[[f64; B]],
        sparse: &[(usize, [f64; B])],
        rows: Range<usize>,
    ) {
        let n = self.n;
        assert_eq!(y.len(), self.padded_len(), "padded increment");
        assert!(s.len() == n && p.len() == n, "lane vectors");
        assert!(rows.end <= n, "rows");
        assert!(
            sparse.iter().all(|(r, _)| rows.contains(r)),
            "sparse forces inside the rows"
        );
        // Rows i − 1 and i − 2 (zero before `rows`), kept in registers.
        let mut prev = [[0.0; B]; 2];
        let zero = [0.0; B];
        let mut i = rows.start;
        for (r, f) in sparse.iter().chain(std::iter::once(&(rows.end, zero))) {
            while i < *r {
                prev = self.forward_row::<B, KD, W, false>(i, y, &s[i], &p[i], &zero, prev);
                i += 1;
            }
            if *r < rows.end {
                prev = self.forward_row::<B, KD, W, true>(i, y, &s[i], &p[i], f, prev);
                i += 1;
            }
        }
    }

    /// Row `i` of the forward pass; `prev` holds rows `i − 1` and `i − 2` (kept in
    /// registers) and comes back shifted by one row.
    #[inline(always)]
    fn forward_row<const B: usize, const KD: usize, const W: usize, const EXTRA: bool>(
        &self,
        i: usize,
        y: &mut [[f64; B]],
        si: &[f64; B],
        pi: &[f64; B],
        extra: &[f64; B],
        prev: [[f64; B]; 2],
    ) -> [[f64; B]; 2] {
        let l: &[f64; W] = self.l[i * W..(i + 1) * W].try_into().expect("band row");
        let win: &[[f64; B]; KD] = y[i..i + KD].try_into().expect("band window");
        // The rows older than i − 2 first, in two accumulators, off the critical path;
        // rows i − 2 and i − 1 come last, from registers, so the recurrence from one row
        // to the next is a single multiply-add.
        let mut far = [[0.0; B]; 2];
        for k in 0..KD - 2 {
            for v in 0..B {
                far[k % 2][v] = l[k].mul_add(win[k][v], far[k % 2][v]);
            }
        }
        let mut out = [0.0; B];
        for v in 0..B {
            let b = if EXTRA {
                pi[v] + si[v] + extra[v]
            } else {
                pi[v] + si[v]
            };
            let known = b.mul_add(l[KD], -(far[0][v] + far[1][v]));
            let known = (-l[KD - 2]).mul_add(prev[1][v], known);
            out[v] = (-l[KD - 1]).mul_add(prev[0][v], known);
        }
        y[i + KD] = out;
        [out, prev[0]]
    }

    fn backward_fixed<const B: usize, const KD: usize, const W: usize>(
        &self,
        y: &mut [[f64; B]],
        rows: Range<usize>,
    ) {
        assert_eq!(y.len(), self.padded_len(), "padded increment");
        assert!(rows.end <= self.n, "rows");
        if rows.is_empty() {
            return;
        }
        // pending[k]: row i − k's value minus the terms of the rows already finished (rows
        // before `rows` read as the zeros they hold).
        let mut pending = [[0.0; B]; KD];
        for (k, pk) in pending.iter_mut().enumerate() {
            *pk = y[rows.end - 1 - k + KD];
        }
        for i in rows.rev() {
            let l: &[f64; W] = self.l[i * W..(i + 1) * W].try_into().expect("band row");
            let z = pending[0];
            let mut x = [0.0; B];
            for v in 0..B {
                x[v] = z[v] * l[KD];
            }
            y[i + KD] = x;
            // Row i's column of Lᵀ (scaled: L[i][j]/L[i][i] times z = L[i][j]·x_i).
            for k in 0..KD - 1 {
                for v in 0..B {
                    pending[k][v] = (-l[KD - 1 - k]).mul_add(z[v], pending[k + 1][v]);
                }
            }
            let entering = y[i];
            for v in 0..B {
                pending[KD - 1][v] = (-l[0]).mul_add(z[v], entering[v]);
            }
        }
    }

    fn update_fixed<const B: usize, const NZ: usize, const WIN: usize>(
        &self,
        delta: &[[f64; B]],
        q: &mut [[f64; B]],
        s: &mut [[f64; B]],
        p: &mut [[f64; B]],
        rows: Range<usize>,
    ) {
        let (n, kd) = (self.n, self.kd);
        assert_eq!(delta.len(), self.padded_len(), "padded increment");
        assert!(q.len() == n && s.len() == n && p.len() == n, "lane vectors");
        assert!(WIN.is_power_of_two() && WIN > 2 * kd, "mass window");
        assert_eq!(NZ, self.nz, "mass slots");
        assert!(rows.end <= n, "rows");
        let (cb, cm, cp) = (self.cb, self.cm, self.cp);
        let r = rows.clone();
        let rows = self.mass_index[r.clone()]
            .iter()
            .zip(delta[r.start..].windows(WIN))
            .zip(
                q[r.clone()]
                    .iter_mut()
                    .zip(s[r.clone()].iter_mut().zip(p[r].iter_mut())),
            );
        for ((&id, win), (qi, (si, pi))) in rows {
            let id = id as usize;
            let cols: &[u8; NZ] = self.mass_cols[id * NZ..(id + 1) * NZ]
                .try_into()
                .expect("mass row");
            let vals: &[f64; NZ] = self.mass_vals[id * NZ..(id + 1) * NZ]
                .try_into()
                .expect("mass row");
            let win: &[[f64; B]; WIN] = win.try_into().expect("mass window");
            let mut acc = [[0.0; B]; 2];
            for k in 0..NZ {
                // The mask keeps the index inside the window without a bounds check.
                let x = &win[cols[k] as usize & (WIN - 1)];
                for v in 0..B {
                    acc[k % 2][v] = vals[k].mul_add(x[v], acc[k % 2][v]);
                }
            }
            let d = win[kd];
            for v in 0..B {
                let md = acc[0][v] + acc[1][v];
                let b = pi[v] + si[v];
                qi[v] += d[v];
                si[v] = cm.mul_add(md, cb.mul_add(b, si[v]));
                pi[v] = cp.mul_add(md, -pi[v]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test_matrix(n: usize, kd: usize, seed: usize) -> SymBanded {
        let mut a = SymBanded::zeros(n, kd);
        for i in 0..n {
            a.add(i, i, 10.0 + ((i + seed) % 5) as f64);
            for d in 1..=kd.min(i) {
                a.add(i, i - d, 1.0 / (1.0 + d as f64 + ((i + seed) % 3) as f64));
            }
        }
        a
    }

    const COEF: StepCoefficients = StepCoefficients {
        a2: 3.0,
        am: 0.7,
        inv_b: 0.5,
        two_dt: 1.5,
    };

    /// Each pass against the matrices it stands for, lane by lane, for several
    /// bandwidths (padded and not) and with sparse forces; the update against the
    /// unscaled state it stands for (`s' = −ŝ/2`, `p = p̂·Δt/4`).
    #[test]
    fn passes_match_the_matrices() {
        // (bandwidth of K_int, bandwidth of M): each padded bandwidth, with a mass row
        // stored in fewer slots than the window (as for the line's sparse mass rows).
        for (kd, mkd) in [(1, 1), (7, 7), (9, 9), (20, 2), (40, 2), (40, 25)] {
            let n = 100;
            let kint = test_matrix(n, kd, 0);
            let mass = test_matrix(n, mkd, 1);
            let factor = kint.cholesky().unwrap();
            let c = COEF;
            let step = DenseStep::new(&factor, &mass, c).unwrap();
            let pad = step.pad();
            let lane = |f: fn(f64) -> f64, shift: f64| -> Vec<[f64; 2]> {
                (0..n)
                    .map(|i| [f(i as f64 * 0.3 + shift), f(i as f64 * 0.7 - shift)])
                    .collect()
            };
            let (s, p) = (lane(f64::sin, 0.1), lane(f64::cos, 0.4));
            let sparse = vec![(0, [1.0, 2.0]), (33, [-3.0, 0.5]), (n - 1, [0.25, 4.0])];
            let mut y = vec![[0.0; 2]; step.padded_len()];
            step.forward(&mut y, &s, &p, &sparse, 0..n);
            step.backward(&mut y, 0..n);
            for v in 0..2 {
                let mut b: Vec<f64> = (0..n).map(|i| p[i][v] + s[i][v]).collect();
                for (r, f) in &sparse {
                    b[*r] += f[v];
                }
                let x: Vec<f64> = (0..n).map(|i| y[i + pad][v]).collect();
                for (u, w) in kint.mul_vec(&x).iter().zip(&b) {
                    assert!((u - w).abs() < 1e-12, "kd {kd}: solve {u} vs {w}");
                }
            }
            assert!(y[..pad].iter().chain(&y[n + pad..]).all(|r| r == &[0.0; 2]));
            let (mut q, mut s2, mut p2) = (lane(f64::cos, 1.0), s.clone(), p.clone());
            step.update(&y, &mut q, &mut s2, &mut p2, 0..n);
            for v in 0..2 {
                let x: Vec<f64> = (0..n).map(|i| y[i + pad][v]).collect();
                let md = mass.mul_vec(&x);
                let q0 = lane(f64::cos, 1.0);
                for i in 0..n {
                    let b = p[i][v] + s[i][v];
                    assert!((q[i][v] - q0[i][v] - x[i]).abs() < 1e-15);
                    let s_old = -0.5 * s[i][v];
                    let s_new = s_old + (b - c.am * md[i]) * c.inv_b;
                    let s_want = DenseStep::scaled_stiffness_term(s_new);
                    assert!((s2[i][v] - s_want).abs() < 1e-12, "kd {kd}: s row {i}");
                    let p_new = c.two_dt * md[i] - p[i][v] / c.a2;
                    assert!(
                        (p2[i][v] - c.a2 * p_new).abs() < 1e-12,
                        "kd {kd}: p row {i}"
                    );
                }
            }
            // A force's share in ŝ is that of f/B in s'.
            assert_eq!(step.force_share(3.0), -2.0 * 3.0 * c.inv_b);
        }
    }

    /// Passes over a part of the rows: a right-hand side that is zero outside rows
    /// 120..140, solved over 120 − w..140 + w, matches the full solve there (the rest of
    /// the solution decays below 1e-13 of its peak within w rows), and leaves every other
    /// row untouched; the update over a part changes that part only.
    #[test]
    fn passes_over_part_of_the_rows() {
        let n = 300;
        let kint = test_matrix(n, 7, 0);
        let mass = test_matrix(n, 7, 1);
        let step = DenseStep::new(&kint.cholesky().unwrap(), &mass, COEF).unwrap();
        let pad = step.pad();
        let lane = |i: usize, v: usize| {
            if (120..140).contains(&i) {
                ((i * (v + 1)) as f64 * 0.37).sin()
            } else {
                0.0
            }
        };
        let s: Vec<[f64; 2]> = (0..n).map(|i| [lane(i, 0), lane(i, 1)]).collect();
        let p = vec![[0.0; 2]; n];
        let sparse = vec![(125, [1.0, -2.0])];
        let mut full = vec![[0.0; 2]; step.padded_len()];
        step.forward(&mut full, &s, &p, &sparse, 0..n);
        step.backward(&mut full, 0..n);
        let w = 80;
        let rows = 120 - w..140 + w;
        let mut part = vec![[0.0; 2]; step.padded_len()];
        step.forward(&mut part, &s, &p, &sparse, rows.clone());
        step.backward(&mut part, rows.clone());
        let peak = full.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            for v in 0..2 {
                let (a, b) = (part[i + pad][v], full[i + pad][v]);
                if rows.contains(&i) {
                    assert!((a - b).abs() < 1e-13 * peak, "row {i}: {a} vs {b}");
                } else {
                    assert_eq!(a, 0.0, "row {i} outside the rows");
                }
            }
        }
        // The update over the rows equals the full update there, the rest untouched.
        let q0 = vec![[1.0, 2.0]; n];
        let (mut qa, mut sa, mut pa) = (q0.clone(), s.clone(), p.clone());
        let (mut qb, mut sb, mut pb) = (q0.clone(), s.clone(), p.clone());
        step.update(&part, &mut qa, &mut sa, &mut pa, 0..n);
        step.update(&part, &mut qb, &mut sb, &mut pb, rows.clone());
        for i in 0..n {
            if rows.contains(&i) {
                assert_eq!((qa[i], sa[i], pa[i]), (qb[i], sb[i], pb[i]), "row {i}");
            } else {
                assert_eq!((qb[i], sb[i], pb[i]), (q0[i], s[i], p[i]), "row {i}");
            }
        }
    }

    #[test]
    fn repeated_mass_rows_are_stored_once() {
        let mut m = SymBanded::zeros(100, 2);
        for i in 0..100 {
            m.add(i, i, 4.0);
            for d in 1..=2.min(i) {
                m.add(i, i - d, 1.0);
            }
        }
        let step = DenseStep::new(&m.cholesky().unwrap(), &m, COEF).unwrap();
        // Two rows at each end differ (the band is cut there); the interior repeats.
        assert_eq!(step.distinct_mass_rows(), 5);
    }
}
