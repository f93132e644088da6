//! Each lane's rows within the batch's interleaved state: the ranges they cover, the
//! masks that give each lane its own rows, and the per-row sums of the lanes' sparse
//! forces.

use std::ops::Range;

/// The smallest range holding both `a` and `b` (an empty one holds nothing).
pub(super) fn cover(a: Range<usize>, b: Range<usize>) -> Range<usize> {
    if a.is_empty() {
        b
    } else if b.is_empty() {
        a
    } else {
        a.start.min(b.start)..a.end.max(b.end)
    }
}

/// Each lane's rows to keep: `[start, end)` per lane (`start ≥ end` keeps none), with
/// `None` for a lane left alone.
pub(super) struct Keep<const B: usize> {
    start: [usize; B],
    end: [usize; B],
}

impl<const B: usize> Keep<B> {
    pub(super) fn new(ranges: impl Fn(usize) -> Option<Range<usize>>) -> Self {
        let mut k = Self {
            start: [0; B],
            end: [usize::MAX; B],
        };
        for l in 0..B {
            if let Some(r) = ranges(l) {
                (k.start[l], k.end[l]) = if r.is_empty() {
                    (1, 0)
                } else {
                    (r.start, r.end)
                };
            }
        }
        k
    }

    /// Sets each lane's rows of `rows` outside its own to zero in `v` (`offset` rows of
    /// padding), visiting only the rows where some lane has some to zero.
    pub(super) fn zero_outside(&self, v: &mut [[f64; B]], rows: Range<usize>, offset: usize) {
        let inner_start = self.start.iter().copied().max().unwrap_or(0);
        let inner_end = self.end.iter().copied().min().unwrap_or(usize::MAX);
        let first = rows.start..inner_start.clamp(rows.start, rows.end);
        let last = inner_end.clamp(first.end, rows.end)..rows.end;
        for r in first.chain(last) {
            let row = &mut v[r + offset];
            for l in 0..B {
                let keep = self.start[l] <= r && r < self.end[l];
                row[l] = if keep { row[l] } else { 0.0 };
            }
        }
    }
}

/// Each lane's rows of its `touched` between its first and last row not at rest (`ŝ` or
/// `p̂` above `rest` in magnitude), as a run alone finds them; its rows at rest outside
/// those are set exactly to rest. One scan up from the start and one down from the end
/// serve every lane.
pub(super) fn at_rest_trimmed<const B: usize>(
    s: &mut [[f64; B]],
    p: &mut [[f64; B]],
    touched: &[Option<Range<usize>>; B],
    rest: f64,
) -> [Option<Range<usize>>; B] {
    let all = touched
        .iter()
        .flatten()
        .fold(0..0, |a, r| cover(a, r.clone()));
    let moves = |i: usize| -> [bool; B] {
        std::array::from_fn(|l| s[i][l].abs() > rest || p[i][l].abs() > rest)
    };
    let inside = |l: usize, i: usize| touched[l].as_ref().is_some_and(|r| r.contains(&i));
    let mut lo: [Option<usize>; B] = [None; B];
    let mut hi: [Option<usize>; B] = [None; B];
    let wanted = touched
        .iter()
        .filter(|t| t.as_ref().is_some_and(|r| !r.is_empty()))
        .count();
    let mut found = 0;
    for i in all.clone() {
        if found == wanted {
            break;
        }
        let m = moves(i);
        for l in 0..B {
            if lo[l].is_none() && m[l] && inside(l, i) {
                lo[l] = Some(i);
                found += 1;
            }
        }
    }
    found = 0;
    let wanted = lo.iter().flatten().count();
    for i in all.clone().rev() {
        if found == wanted {
            break;
        }
        let m = moves(i);
        for l in 0..B {
            if lo[l].is_some() && hi[l].is_none() && m[l] && inside(l, i) {
                hi[l] = Some(i + 1);
                found += 1;
            }
        }
    }
    let moving: [Option<Range<usize>>; B] = std::array::from_fn(|l| {
        touched[l].as_ref().map(|t| match (lo[l], hi[l]) {
            (Some(a), Some(b)) => a..b,
            _ => t.end..t.end,
        })
    });
    let keep = Keep::new(|l| moving[l].clone());
    keep.zero_outside(s, all.clone(), 0);
    keep.zero_outside(p, all, 0);
    moving
}

/// Sums `(row, lane, force)` entries into one `(row, forces of every lane)` entry per row,
/// sorted by row, in `out`; `flat` is a buffer.
pub(super) fn merge_sparse<const B: usize>(
    out: &mut Vec<(usize, [f64; B])>,
    flat: &mut Vec<(usize, usize, usize, f64)>,
    entries: impl Iterator<Item = (usize, usize, f64)>,
) {
    out.clear();
    flat.clear();
    flat.extend(entries.enumerate().map(|(k, (r, l, f))| (r, k, l, f)));
    // By row, then in the order given, so the lanes' sums keep the order of their lists
    // (an unstable sort on both keys: the stable one would allocate).
    flat.sort_unstable_by_key(|e| (e.0, e.1));
    for &(row, _, lane, f) in flat.iter() {
        match out.last_mut() {
            Some((r, fs)) if *r == row => fs[lane] += f,
            _ => {
                let mut fs = [0.0; B];
                fs[lane] = f;
                out.push((row, fs));
            }
        }
    }
}
