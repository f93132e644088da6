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
//! pre-scaled by their reciprocal pivot, so each row's recurrence waits on a single
//! multiply-add: both triangular passes keep the two latest rows in registers. Up to a
//! half-bandwidth of 7 they run over each row's own profile rather than the padded band
//! (the mesh interleaves the wires, so the rows of the paper's mesh reach back 2 to 7 rows,
//! 4.5 on average, and those of `Lᵀ` forward 4 to 7, 5.2 on average), in blocks of six
//! rows whose lengths are fixed at compile time for the two-to-one mesh; wider bands use
//! the band kernels, fixed at 15, 31 or 63. `M` is stored as its distinct rows, each as
//! its nonzeros only, plus an index (uniform elements give a few hundred distinct rows on
//! thousands, with at most six nonzeros each).
//!
//! Every pass runs over a range of rows; outside it the increment is zero (the caller's
//! rows at rest, see [`crate::IntegrationParameters::rest_tolerance`]).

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
    /// For the band kernels (wider bands): row `i` is `L[i][i−kd..i]/L[i][i]`, then
    /// `1/L[i][i]` (`kd + 1` values); empty when `profile` is used.
    l: Vec<f64>,
    /// Row profiles of `L` and `Lᵀ`, when the padded bandwidth is [`PROFILE_MAX`]: the
    /// triangular passes then run over them, not over `l`.
    profile: Option<Profiles>,
    /// Slots per stored row of `M` (its most nonzeros, rounded up to 6, 8, 16, … 128).
    nz: usize,
    /// Distinct rows of `M` as their nonzero entries, `nz` slots each: offset `k` in
    /// `0..2kd+1` of `M[i][i − kd + k]`, padded with zeros at offset `kd`.
    mass_cols: Vec<u8>,
    /// The values of those entries.
    mass_vals: Vec<f64>,
    /// Row `i` of `M` is `mass_rows[mass_index[i]]`.
    mass_index: Vec<u32>,
    /// `M`'s rows in blocks of the two-to-one mesh, for the update pass (else `None`).
    mass_blocks: Option<MassBlocks>,
    /// Update of `ŝ`: `ŝ += cb·b + cm·M·δ`, `cb = −2/B`, `cm = 2·A/B`.
    cb: f64,
    cm: f64,
    /// Update of `p̂`: `p̂ = cp·M·δ − p̂`, `cp = (4/Δt)·(2/Δt)`.
    cp: f64,
}

/// Largest half-bandwidth whose triangular passes run row by row over the profile.
pub(crate) const PROFILE_MAX: usize = 7;

/// A triangular factor by rows, each row as its own profile: row `i` holds `len[i] + 1`
/// values `[c, a_1, …, a_len]` at `offset[i]`, for the recurrence
/// `x_i = c·r_i − Σ_k a_k·x_{i∓k}` (forward: `L`'s row, `c = 1/L[i][i]`,
/// `a_k = L[i][i−k]·c`; backward: `Lᵀ`'s row, `a_k = L[i+k][i]·c`).
///
/// Why: the mesh interleaves the two wires, so `L`'s rows differ in length (2 to 7 for
/// the paper's mesh, 4.5 on average); a pass over the padded band would spend 7 on each.
#[derive(Debug, Clone)]
struct Profile {
    len: Vec<u8>,
    offset: Vec<u32>,
    vals: Vec<f64>,
}

impl Profile {
    /// From `len[i]` and the entry `a(i, k)` for `k` in `1..=len[i]`.
    fn new(n: usize, dinv: &[f64], len: Vec<u8>, a: impl Fn(usize, usize) -> f64) -> Self {
        let mut offset = Vec::with_capacity(n);
        let mut vals = Vec::new();
        for i in 0..n {
            offset.push(vals.len() as u32);
            vals.push(dinv[i]);
            vals.extend((1..=len[i] as usize).map(|k| a(i, k) * dinv[i]));
        }
        Self { len, offset, vals }
    }

    #[inline(always)]
    fn row(&self, i: usize) -> (usize, &[f64]) {
        let (len, at) = (self.len[i] as usize, self.offset[i] as usize);
        (len, &self.vals[at..at + len + 1])
    }
}

#[derive(Debug, Clone)]
struct Profiles {
    forward: Profile,
    backward: Profile,
    /// Rows made of whole blocks of [`BLOCK`] rows with the profiles [`FWD_BLOCK`] and
    /// [`BWD_BLOCK`], each starting at `blocks.start + 6·m` (run by the block kernels).
    blocks: Range<usize>,
}

/// Rows per block of the periodic profile.
const BLOCK: usize = 6;
/// The row lengths of `L` and `Lᵀ` over one period of a mesh that interleaves the contact
/// wire's nodes two to one with the messenger wire's (the paper's 20 and 10 elements
/// between droppers, and any mesh in that ratio): one messenger node and two contact-wire
/// nodes, two DoFs each. Blocks of such rows run with their lengths fixed at compile time;
/// other rows and meshes use [`profile_row_any`].
const FWD_BLOCK: [usize; BLOCK] = [2, 3, 6, 7, 4, 5];
const BWD_BLOCK: [usize; BLOCK] = [5, 4, 7, 6, 5, 4];

/// Offsets of the rows' values in a block, and the block's total.
const fn block_offsets(len: [usize; BLOCK]) -> [usize; BLOCK + 1] {
    let mut off = [0; BLOCK + 1];
    let mut k = 0;
    while k < BLOCK {
        off[k + 1] = off[k] + len[k] + 1;
        k += 1;
    }
    off
}
const FWD_OFF: [usize; BLOCK + 1] = block_offsets(FWD_BLOCK);
const BWD_OFF: [usize; BLOCK + 1] = block_offsets(BWD_BLOCK);
/// Rows a block's window holds: the block and the 7 rows on the side it reads.
const BLOCK_WIN: usize = BLOCK + PROFILE_MAX;

/// Row `K` of a forward block: `win[PROFILE_MAX + K]` from the rows before it.
#[inline(always)]
fn forward_block_row<const B: usize, const LEN: usize, const K: usize, const OFF: usize>(
    v: &[f64],
    win: &mut [[f64; B]; BLOCK_WIN],
    r: &[f64; B],
    near: &mut [[f64; B]; 2],
) {
    let out = profile_row::<B, LEN>(&v[OFF..], r, near, |k| win[PROFILE_MAX + K - k]);
    win[PROFILE_MAX + K] = out;
    *near = [out, near[0]];
}

/// Row `K` of a backward block: `win[K]` from the rows after it.
#[inline(always)]
fn backward_block_row<const B: usize, const LEN: usize, const K: usize, const OFF: usize>(
    v: &[f64],
    win: &mut [[f64; B]; BLOCK_WIN],
    near: &mut [[f64; B]; 2],
) {
    let r = win[K];
    let out = profile_row::<B, LEN>(&v[OFF..], &r, near, |k| win[K + k]);
    win[K] = out;
    *near = [out, near[0]];
}

/// One row of a profile recurrence: `c·r − Σ_k a_k·x_k` with `x_1`, `x_2` in `near`
/// (registers, the chain from row to row) and `x_k`, `k ≥ 3`, from `far(k)`.
#[inline(always)]
fn profile_row<const B: usize, const LEN: usize>(
    v: &[f64],
    r: &[f64; B],
    near: &[[f64; B]; 2],
    far: impl Fn(usize) -> [f64; B],
) -> [f64; B] {
    let v = &v[..LEN + 1];
    // Off the critical path, in two accumulators.
    let mut acc = [[0.0; B]; 2];
    for k in 3..=LEN {
        let x = far(k);
        for l in 0..B {
            acc[k % 2][l] = v[k].mul_add(x[l], acc[k % 2][l]);
        }
    }
    let mut out = [0.0; B];
    for l in 0..B {
        let mut known = r[l].mul_add(v[0], -(acc[0][l] + acc[1][l]));
        if LEN >= 2 {
            known = (-v[2]).mul_add(near[1][l], known);
        }
        out[l] = if LEN >= 1 {
            (-v[1]).mul_add(near[0][l], known)
        } else {
            known
        };
    }
    out
}

/// [`profile_row`] for a row length known at run time (at most [`PROFILE_MAX`]).
#[inline(always)]
fn profile_row_any<const B: usize>(
    len: usize,
    v: &[f64],
    r: &[f64; B],
    near: &[[f64; B]; 2],
    far: impl Fn(usize) -> [f64; B],
) -> [f64; B] {
    match len {
        0 => profile_row::<B, 0>(v, r, near, far),
        1 => profile_row::<B, 1>(v, r, near, far),
        2 => profile_row::<B, 2>(v, r, near, far),
        3 => profile_row::<B, 3>(v, r, near, far),
        4 => profile_row::<B, 4>(v, r, near, far),
        5 => profile_row::<B, 5>(v, r, near, far),
        6 => profile_row::<B, 6>(v, r, near, far),
        _ => profile_row::<B, 7>(v, r, near, far),
    }
}

/// `M`'s row patterns over one block of the two-to-one mesh (the rows of [`FWD_BLOCK`]):
/// the columns, relative to the row, that may hold a nonzero (equal elements cancel some
/// of them, so a row's own nonzeros are a subset).
const MASS_BLOCK: [[isize; 6]; BLOCK] = [
    [-2, -1, 0, 1, 4, 5],
    [-3, -2, -1, 0, 3, 4],
    [-6, -5, 0, 1, 6, 7],
    [-7, -6, -1, 0, 5, 6],
    [-4, -3, 0, 1, 2, 3],
    [-5, -4, -1, 0, 1, 2],
];
/// Rows an update block's window holds: the block and 7 rows on each side.
const MASS_WIN: usize = BLOCK + 2 * PROFILE_MAX;

/// `M`'s rows laid out for blocks of [`MASS_BLOCK`]: row `i`'s values on its pattern are
/// `vals[6·index[i]..]` (distinct rows stored once).
#[derive(Debug, Clone)]
struct MassBlocks {
    blocks: Range<usize>,
    index: Vec<u32>,
    vals: Vec<f64>,
}

impl MassBlocks {
    /// `None` unless `M`'s bandwidth is at most [`PROFILE_MAX`] and whole blocks fit.
    fn new(mass: &SymBanded) -> Option<Self> {
        let n = mass.order();
        if mass.half_bandwidth() > PROFILE_MAX {
            return None;
        }
        let kd = mass.half_bandwidth() as isize;
        let row_fits = |i: usize, pattern: &[isize; 6]| {
            (-kd..=kd).all(|o| {
                let j = i as isize + o;
                j < 0 || j >= n as isize || pattern.contains(&o) || mass.get(i, j as usize) == 0.0
            })
        };
        let fits = |r: usize| r + BLOCK <= n && (0..BLOCK).all(|k| row_fits(r + k, &MASS_BLOCK[k]));
        let blocks = longest_block_run(n, fits);
        if blocks.is_empty() {
            return None;
        }
        let mut seen: HashMap<[u64; 6], u32> = HashMap::new();
        let (mut index, mut vals) = (vec![0; n], Vec::new());
        for i in blocks.clone() {
            let pattern = &MASS_BLOCK[(i - blocks.start) % BLOCK];
            let v: [f64; 6] = std::array::from_fn(|k| {
                let j = i as isize + pattern[k];
                if j < 0 || j >= n as isize {
                    0.0
                } else {
                    mass.get(i, j as usize)
                }
            });
            let next = seen.len() as u32;
            index[i] = *seen.entry(v.map(f64::to_bits)).or_insert_with(|| {
                vals.extend(v);
                next
            });
        }
        Some(Self {
            blocks,
            index,
            vals,
        })
    }
}

/// The longest run of whole blocks (each `fits`), over every phase.
fn longest_block_run(n: usize, fits: impl Fn(usize) -> bool) -> Range<usize> {
    let mut blocks = 0..0;
    for phase in 0..BLOCK {
        let mut r = phase;
        while r + BLOCK <= n {
            if fits(r) {
                let start = r;
                while fits(r) {
                    r += BLOCK;
                }
                if r - start > blocks.len() {
                    blocks = start..r;
                }
            } else {
                r += BLOCK;
            }
        }
    }
    blocks
}

/// The whole blocks of `blocks` inside `rows`, as `[first, last)` (`first ≥ last` when
/// there are none; `first` is then where the rows before the blocks end).
fn block_span(blocks: &Range<usize>, rows: &Range<usize>) -> (usize, usize) {
    let from = rows.start.max(blocks.start);
    let first = blocks.start + (from - blocks.start).div_ceil(BLOCK) * BLOCK;
    let to = rows.end.min(blocks.end);
    if first >= to {
        return (rows.end, rows.end);
    }
    let last = first + (to - first) / BLOCK * BLOCK;
    (first, last)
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
        let mut l = Vec::new();
        if kd != PROFILE_MAX {
            let w = kd + 1;
            l = vec![0.0; n * w];
            for i in 0..n {
                for j in i.saturating_sub(fk)..i {
                    l[i * w + kd - (i - j)] = band[i * (fk + 1) + fk - (i - j)] * dinv[i];
                }
                l[i * w + kd] = dinv[i];
            }
        }
        let profile = (kd == PROFILE_MAX).then(|| {
            let at = |i: usize, j: usize| band[i * (fk + 1) + fk - (i - j)];
            // Row i of L reaches back to its first nonzero; column i reaches down to the
            // last row whose reach includes it.
            let first: Vec<usize> = (0..n)
                .map(|i| {
                    (i.saturating_sub(fk)..i)
                        .find(|&j| at(i, j) != 0.0)
                        .unwrap_or(i)
                })
                .collect();
            let mut down = vec![0u8; n];
            for (i, &f) in first.iter().enumerate() {
                for j in f..i {
                    down[j] = down[j].max((i - j) as u8);
                }
            }
            let back: Vec<u8> = (0..n).map(|i| (i - first[i]) as u8).collect();
            // The longest run of whole blocks with the compiled profiles.
            let fits = |r: usize| {
                r + BLOCK <= n
                    && (0..BLOCK).all(|k| {
                        back[r + k] as usize == FWD_BLOCK[k] && down[r + k] as usize == BWD_BLOCK[k]
                    })
            };
            let blocks = longest_block_run(n, fits);
            Profiles {
                forward: Profile::new(n, dinv, back, |i, k| at(i, i - k)),
                backward: Profile::new(n, dinv, down, |i, k| at(i + k, i)),
                blocks,
            }
        });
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
            profile,
            nz,
            mass_cols,
            mass_vals,
            mass_index,
            mass_blocks: (kd == PROFILE_MAX).then(|| MassBlocks::new(mass)).flatten(),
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
        if let Some(pr) = &self.profile {
            return self.forward_profile(pr, y, s, p, sparse, rows);
        }
        match self.kd {
            15 => self.forward_fixed::<B, 15, 16>(y, s, p, sparse, rows),
            31 => self.forward_fixed::<B, 31, 32>(y, s, p, sparse, rows),
            _ => self.forward_fixed::<B, 63, 64>(y, s, p, sparse, rows),
        }
    }

    /// Backward pass over `rows`: `y ← L⁻ᵀ·y` with `y` taken as zero after `rows` (padded
    /// and zero outside `rows`, as for [`Self::forward`]); rows before `rows` are left
    /// zero.
    pub fn backward<const B: usize>(&self, y: &mut [[f64; B]], rows: Range<usize>) {
        if let Some(pr) = &self.profile {
            return self.backward_profile(pr, y, rows);
        }
        match self.kd {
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
        // With few lanes the pass is bound by its instructions, and blocks with the mass
        // pattern fixed at compile time save the index arithmetic (about half the pass for
        // one lane); with eight it is bound by its loads, which blocks do not save (a probe
        // measured them about 5 % slower there).
        if let Some(mb) = self.mass_blocks.as_ref().filter(|_| B <= 4) {
            let (first, last) = block_span(&mb.blocks, &rows);
            self.update_window::<B, 16>(delta, q, s, p, rows.start..first);
            for r0 in (first..last).step_by(BLOCK) {
                self.update_block(mb, r0, delta, q, s, p);
            }
            self.update_window::<B, 16>(delta, q, s, p, last.max(first)..rows.end);
            return;
        }
        // The mass window is 2·kd + 1 rows rounded up to a power of two.
        match self.kd {
            7 => self.update_window::<B, 16>(delta, q, s, p, rows),
            15 => self.update_window::<B, 32>(delta, q, s, p, rows),
            31 => self.update_window::<B, 64>(delta, q, s, p, rows),
            _ => self.update_window::<B, 128>(delta, q, s, p, rows),
        }
    }

    /// [`Self::update`] for the block of rows `r0..r0 + 6`.
    #[inline(always)]
    fn update_block<const B: usize>(
        &self,
        mb: &MassBlocks,
        r0: usize,
        delta: &[[f64; B]],
        q: &mut [[f64; B]],
        s: &mut [[f64; B]],
        p: &mut [[f64; B]],
    ) {
        // Row r0 + j − 7 of the increment is win[j] (the padding is PROFILE_MAX rows).
        let win: &[[f64; B]; MASS_WIN] = delta[r0..][..MASS_WIN].try_into().expect("mass window");
        let q: &mut [[f64; B]; BLOCK] = (&mut q[r0..r0 + BLOCK]).try_into().expect("block");
        let s: &mut [[f64; B]; BLOCK] = (&mut s[r0..r0 + BLOCK]).try_into().expect("block");
        let p: &mut [[f64; B]; BLOCK] = (&mut p[r0..r0 + BLOCK]).try_into().expect("block");
        let index: &[u32; BLOCK] = mb.index[r0..r0 + BLOCK].try_into().expect("block");
        let (cb, cm, cp) = (self.cb, self.cm, self.cp);
        for k in 0..BLOCK {
            let at = 6 * index[k] as usize;
            let v: &[f64; 6] = mb.vals[at..at + 6].try_into().expect("mass row");
            // One sum in column order, as in `update_fixed` (the zero slots add exact
            // zeros), so that both give the same bits.
            let mut md = [0.0; B];
            for (slot, &o) in MASS_BLOCK[k].iter().enumerate() {
                let x = &win[((PROFILE_MAX + k) as isize + o) as usize];
                for l in 0..B {
                    md[l] = v[slot].mul_add(x[l], md[l]);
                }
            }
            let d = win[PROFILE_MAX + k];
            for l in 0..B {
                let md = md[l];
                let b = p[k][l] + s[k][l];
                q[k][l] += d[l];
                s[k][l] = cm.mul_add(md, cb.mul_add(b, s[k][l]));
                p[k][l] = cp.mul_add(md, -p[k][l]);
            }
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

    fn forward_profile<const B: usize>(
        &self,
        pr: &Profiles,
        y: &mut [[f64; B]],
        s: &[[f64; B]],
        p: &[[f64; B]],
        sparse: &[(usize, [f64; B])],
        rows: Range<usize>,
    ) {
        let (n, pad) = (self.n, self.kd);
        assert_eq!(pad, PROFILE_MAX, "profile padding");
        assert_eq!(y.len(), self.padded_len(), "padded increment");
        assert!(
            s.len() == n && p.len() == n && rows.end <= n,
            "lane vectors, rows"
        );
        assert!(
            sparse.iter().all(|(r, _)| rows.contains(r)),
            "sparse forces inside the rows"
        );
        let lf = &pr.forward;
        let sum = |i: usize| -> [f64; B] { std::array::from_fn(|l| p[i][l] + s[i][l]) };
        // Rows i − 1 and i − 2 (zero before `rows`), kept in registers.
        let mut near = [[0.0; B]; 2];
        let single = |i: usize,
                      y: &mut [[f64; B]],
                      near: &mut [[f64; B]; 2],
                      extra: &mut &[(usize, [f64; B])]| {
            let mut r = sum(i);
            if let Some(((at, f), rest)) = extra.split_first() {
                if *at == i {
                    for l in 0..B {
                        r[l] += f[l];
                    }
                    *extra = rest;
                }
            }
            let (len, v) = lf.row(i);
            let out = profile_row_any(len, v, &r, near, |k| y[i + pad - k]);
            y[i + pad] = out;
            *near = [out, near[0]];
        };
        let mut extra = sparse;
        let (first, last) = block_span(&pr.blocks, &rows);
        for i in rows.start..first {
            single(i, y, &mut near, &mut extra);
        }
        for r0 in (first..last).step_by(BLOCK) {
            // A block with a sparse force runs row by row (a few blocks a step).
            if extra.first().is_some_and(|(at, _)| *at < r0 + BLOCK) {
                for i in r0..r0 + BLOCK {
                    single(i, y, &mut near, &mut extra);
                }
                continue;
            }
            let at = lf.offset[r0] as usize;
            let v = &lf.vals[at..at + FWD_OFF[BLOCK]];
            let win: &mut [[f64; B]; BLOCK_WIN] = (&mut y
                [r0 + pad - PROFILE_MAX..r0 + pad + BLOCK])
                .try_into()
                .expect("block window");
            forward_block_row::<B, { FWD_BLOCK[0] }, 0, { FWD_OFF[0] }>(
                v,
                win,
                &sum(r0),
                &mut near,
            );
            forward_block_row::<B, { FWD_BLOCK[1] }, 1, { FWD_OFF[1] }>(
                v,
                win,
                &sum(r0 + 1),
                &mut near,
            );
            forward_block_row::<B, { FWD_BLOCK[2] }, 2, { FWD_OFF[2] }>(
                v,
                win,
                &sum(r0 + 2),
                &mut near,
            );
            forward_block_row::<B, { FWD_BLOCK[3] }, 3, { FWD_OFF[3] }>(
                v,
                win,
                &sum(r0 + 3),
                &mut near,
            );
            forward_block_row::<B, { FWD_BLOCK[4] }, 4, { FWD_OFF[4] }>(
                v,
                win,
                &sum(r0 + 4),
                &mut near,
            );
            forward_block_row::<B, { FWD_BLOCK[5] }, 5, { FWD_OFF[5] }>(
                v,
                win,
                &sum(r0 + 5),
                &mut near,
            );
        }
        for i in last.max(first)..rows.end {
            single(i, y, &mut near, &mut extra);
        }
    }

    fn backward_profile<const B: usize>(
        &self,
        pr: &Profiles,
        y: &mut [[f64; B]],
        rows: Range<usize>,
    ) {
        let pad = self.kd;
        assert_eq!(pad, PROFILE_MAX, "profile padding");
        assert_eq!(y.len(), self.padded_len(), "padded increment");
        assert!(rows.end <= self.n, "rows");
        let lb = &pr.backward;
        // Rows i + 1 and i + 2 (zero after `rows`), kept in registers.
        let mut near = [[0.0; B]; 2];
        let single = |i: usize, y: &mut [[f64; B]], near: &mut [[f64; B]; 2]| {
            let (len, v) = lb.row(i);
            let r = y[i + pad];
            let out = profile_row_any(len, v, &r, near, |k| y[i + pad + k]);
            y[i + pad] = out;
            *near = [out, near[0]];
        };
        let (first, last) = block_span(&pr.blocks, &rows);
        for i in (last.max(first)..rows.end).rev() {
            single(i, y, &mut near);
        }
        for r0 in (first..last).step_by(BLOCK).rev() {
            let at = lb.offset[r0] as usize;
            let v = &lb.vals[at..at + BWD_OFF[BLOCK]];
            let win: &mut [[f64; B]; BLOCK_WIN] = (&mut y[r0 + pad..r0 + pad + BLOCK_WIN])
                .try_into()
                .expect("block window");
            backward_block_row::<B, { BWD_BLOCK[5] }, 5, { BWD_OFF[5] }>(v, win, &mut near);
            backward_block_row::<B, { BWD_BLOCK[4] }, 4, { BWD_OFF[4] }>(v, win, &mut near);
            backward_block_row::<B, { BWD_BLOCK[3] }, 3, { BWD_OFF[3] }>(v, win, &mut near);
            backward_block_row::<B, { BWD_BLOCK[2] }, 2, { BWD_OFF[2] }>(v, win, &mut near);
            backward_block_row::<B, { BWD_BLOCK[1] }, 1, { BWD_OFF[1] }>(v, win, &mut near);
            backward_block_row::<B, { BWD_BLOCK[0] }, 0, { BWD_OFF[0] }>(v, win, &mut near);
        }
        for i in (rows.start..first).rev() {
            single(i, y, &mut near);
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
            // One sum in column order (see `update_block`).
            let mut md = [0.0; B];
            for k in 0..NZ {
                // The mask keeps the index inside the window without a bounds check.
                let x = &win[cols[k] as usize & (WIN - 1)];
                for v in 0..B {
                    md[v] = vals[k].mul_add(x[v], md[v]);
                }
            }
            let d = win[kd];
            for v in 0..B {
                let md = md[v];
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

    /// The catenary's own `K_int` (two to one mesh): the profile passes, blocks included,
    /// against the plain banded solve, over the whole line and over a part of it.
    #[test]
    fn profile_blocks_match_the_band_solve() {
        use panhead_ocl_model::{Catenary, CatenaryConfig};
        let mut c = CatenaryConfig::default();
        c.geometry.spans = 2;
        c.mesh.contact_wire_elements = 4;
        c.mesh.messenger_wire_elements = 2;
        let cat = Catenary::new(&c).unwrap();
        let (m, k) = (cat.mass(), cat.stiffness());
        let mut kint = k.clone();
        kint.scale_add(2.2, 6.4e7, m);
        let factor = kint.cholesky().unwrap();
        let step = DenseStep::new(&factor, m, COEF).unwrap();
        let n = factor.order();
        let pr = step.profile.as_ref().expect("profile kernels");
        assert!(
            pr.blocks.len() > n * 9 / 10,
            "blocks {:?} of {n}",
            pr.blocks
        );
        let pad = step.pad();
        let lane = |i: usize, v: usize| ((i * (v + 3)) as f64 * 0.61).sin();
        let s: Vec<[f64; 2]> = (0..n).map(|i| [lane(i, 0), lane(i, 1)]).collect();
        let p: Vec<[f64; 2]> = (0..n).map(|i| [lane(i, 2), 0.5]).collect();
        // Sparse forces inside blocks, at block starts and just before the part's end.
        let sparse = [(40, [1.0, 2.0]), (61, [-3.0, 0.5]), (n - 2, [0.25, 4.0])];
        for rows in [0..n, 30..n - 1] {
            let mut y = vec![[0.0; 2]; step.padded_len()];
            let sp: Vec<_> = sparse
                .iter()
                .filter(|(r, _)| rows.contains(r))
                .cloned()
                .collect();
            step.forward(&mut y, &s, &p, &sp, rows.clone());
            step.backward(&mut y, rows.clone());
            for v in 0..2 {
                let mut b: Vec<f64> = (0..n).map(|i| p[i][v] + s[i][v]).collect();
                for (r, f) in &sp {
                    b[*r] += f[v];
                }
                // The part's solve is that of the right-hand side zero before its rows,
                // cut after them.
                let mut want = vec![0.0; n];
                want[rows.clone()].copy_from_slice(&b[rows.clone()]);
                let mut fw = want.clone();
                let band = factor.lower_band();
                let (kd, dinv) = (factor.half_bandwidth(), factor.reciprocal_pivots());
                for i in rows.clone() {
                    let mut t = fw[i];
                    for j in i.saturating_sub(kd).max(rows.start)..i {
                        t -= band[i * (kd + 1) + kd - (i - j)] * fw[j];
                    }
                    fw[i] = t * dinv[i];
                }
                for i in rows.clone().rev() {
                    let mut t = fw[i];
                    for j in i + 1..(i + kd + 1).min(rows.end) {
                        t -= band[j * (kd + 1) + kd - (j - i)] * fw[j];
                    }
                    fw[i] = t * dinv[i];
                }
                for i in 0..n {
                    let got = y[i + pad][v];
                    let w = if rows.contains(&i) { fw[i] } else { 0.0 };
                    assert!(
                        (got - w).abs() <= 1e-12 * (1.0 + w.abs()),
                        "row {i}: {got} vs {w}"
                    );
                }
            }
            // The update in blocks against the row-by-row one: the same sums in the same
            // order (zero slots where equal elements cancel add exact zeros), so equal.
            let mb = step.mass_blocks.as_ref().expect("mass blocks");
            assert!(
                mb.blocks.len() > n * 9 / 10,
                "mass blocks {:?} of {n}",
                mb.blocks
            );
            let mut plain = step.clone();
            plain.mass_blocks = None;
            let q0: Vec<[f64; 2]> = (0..n).map(|i| [lane(i, 4), lane(i, 5)]).collect();
            let (mut qa, mut sa, mut pa) = (q0.clone(), s.clone(), p.clone());
            let (mut qb, mut sb, mut pb) = (q0.clone(), s.clone(), p.clone());
            step.update(&y, &mut qa, &mut sa, &mut pa, rows.clone());
            plain.update(&y, &mut qb, &mut sb, &mut pb, rows.clone());
            for i in 0..n {
                for v in 0..2 {
                    let pairs = [
                        (qa[i][v], qb[i][v]),
                        (sa[i][v], sb[i][v]),
                        (pa[i][v], pb[i][v]),
                    ];
                    for (a, b) in pairs {
                        assert!(a == b, "row {i}: {a} vs {b}");
                    }
                }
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
