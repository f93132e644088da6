//! Influence columns of `K_int⁻¹`, computed once per DoF and kept.
//!
//! With Δt = 0.25 ms the mass term dominates `K_int`, so `K_int⁻¹` decays geometrically
//! away from the diagonal: a column is stored only on the window where it exceeds the
//! tolerance. Columns depend on `K_int` alone, so runs that share it share the cache; each
//! column is filled once, by whichever run needs it first, so runs on several threads share
//! one cache and still get identical columns.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use panhead_ocl_model::banded::BandedCholesky;

/// One stored column: `K_int⁻¹·e_i` on rows `[start, start + values.len())`.
#[derive(Debug, Clone)]
pub struct Column {
    /// First stored row.
    pub start: usize,
    /// The values.
    pub values: Vec<f64>,
}

impl Column {
    /// Entry at row `j` (zero outside the window).
    #[inline]
    pub fn at(&self, j: usize) -> f64 {
        j.checked_sub(self.start)
            .and_then(|k| self.values.get(k))
            .copied()
            .unwrap_or(0.0)
    }
}

/// The cache of influence columns.
#[derive(Debug)]
pub struct Influence {
    half_width: usize,
    columns: Vec<OnceLock<Column>>,
    count: AtomicUsize,
}

impl Influence {
    /// Chooses the window half-width for `factor` so that a column probed in the middle
    /// has fallen below `tolerance` of its peak at the window's edge.
    pub fn new(factor: &BandedCholesky, tolerance: f64) -> Self {
        let n = factor.order();
        let probe = n / 2;
        let fits = |w: usize| {
            let (lo, col) = factor.inverse_column_window(probe, w);
            let peak = col.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let edge = col[..(probe - lo).clamp(1, 8)]
                .iter()
                .chain(col[col.len().saturating_sub(8)..].iter())
                .fold(0.0f64, |m, v| m.max(v.abs()));
            edge <= tolerance * peak || w >= n
        };
        // Doubling, then bisection to 8 rows: every row of the windows costs a multiply-add
        // per force and step.
        let mut w = 32;
        while !fits(w) {
            w *= 2;
        }
        let mut short = w / 2;
        while w - short > 8 {
            let mid = (short + w) / 2;
            if fits(mid) {
                w = mid;
            } else {
                short = mid;
            }
        }
        Self {
            half_width: w,
            columns: (0..n).map(|_| OnceLock::new()).collect(),
            count: AtomicUsize::new(0),
        }
    }

    /// Half-width of the stored windows (rows).
    pub fn half_width(&self) -> usize {
        self.half_width
    }

    /// Number of columns computed so far.
    pub fn len(&self) -> usize {
        self.count.load(Ordering::Relaxed)
    }

    /// Makes sure column `i` is present.
    pub fn ensure(&self, factor: &BandedCholesky, i: usize) {
        self.columns[i].get_or_init(|| {
            self.count.fetch_add(1, Ordering::Relaxed);
            let (start, values) = factor.inverse_column_window(i, self.half_width);
            Column { start, values }
        });
    }

    /// Rows `[lo, hi)` covered by the columns of `dofs` (each computed first); `lo ≥ hi`
    /// when `dofs` is empty.
    pub fn span(&self, dofs: impl IntoIterator<Item = usize>) -> (usize, usize) {
        dofs.into_iter().fold((usize::MAX, 0), |(lo, hi), d| {
            let col = self.column(d);
            (lo.min(col.start), hi.max(col.start + col.values.len()))
        })
    }

    /// Column `i` (call [`Self::ensure`] first).
    pub fn column(&self, i: usize) -> &Column {
        self.columns[i]
            .get()
            .expect("influence column computed before use")
    }
}
