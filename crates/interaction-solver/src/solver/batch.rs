//! Up to `B` runs advancing together ("lanes"): the catenary's state of every lane as
//! interleaved rows, the buffers of the passes, and each run's [`Lane`].
//!
//! Each lane gets exactly what its run alone would get, bit for bit. The dense passes
//! run over the union of the lanes' rows, and three masks give each lane its own: after
//! the forward pass a lane's rows past its own solve are zeroed (so the backward pass
//! starts at its end, as alone), after the backward pass its rows before its solve are
//! zeroed, and after the update its state outside the rows it touched is set back to
//! rest. Rows before a lane's solve hold a zero right-hand side, so the forward pass
//! gives them zero. A lane that ends is emptied (its state set to rest) and may take the
//! next run at once, whatever the others are doing.

use std::ops::Range;

use super::energy::Energy;
use super::lane::Lane;
use super::rows::{at_rest_trimmed, cover, merge_sparse, Keep};
use super::system::Known;
use super::{Run, Simulation};
use crate::error::SolverError;
use crate::output::RunOutput;
use crate::step::DenseStep;

/// Relative size below which a dropper's force counts as equal to its slack-at-rest
/// force: the difference is then rounding of `k'·e + g` against `k·e` (about 1e-16).
const PHI_ROUNDING: f64 = 1e-12;

/// The lanes whose runs have steps left: index, job and lane.
fn active<J>(slots: &mut [Option<(J, Lane)>]) -> impl Iterator<Item = (usize, &mut J, &mut Lane)> {
    slots
        .iter_mut()
        .enumerate()
        .filter_map(|(l, slot)| match slot {
            Some((job, lane)) if !lane.is_done() => Some((l, job, lane)),
            _ => None,
        })
}

/// Lane `l`'s run, if it has steps left.
fn lane_of<J>(slots: &[Option<(J, Lane)>], l: usize) -> Option<&Lane> {
    slots[l]
        .as_ref()
        .map(|(_, lane)| lane)
        .filter(|lane| !lane.is_done())
}

/// Adds each lane's influence correction (its first row and values, see
/// [`Batch::step`]) to its column of the padded increment `delta`, in blocks of rows that
/// stay in L1 while every lane adds its share: each row of the increment comes from memory
/// once, not once per lane (a lane's correction spans thousands of rows a step at
/// 100 km/h). Each value gets the one addition it would get alone.
fn add_corrections<const B: usize>(
    delta: &mut [[f64; B]],
    pad: usize,
    corrections: &[(usize, Vec<f64>)],
    cuts: &mut Vec<usize>,
) {
    // The rows where the set of lanes with a correction changes, so that between two of
    // them every row takes the same lanes (`cuts` is kept: no allocation a step).
    cuts.clear();
    cuts.extend(
        corrections
            .iter()
            .filter(|(_, c)| !c.is_empty())
            .flat_map(|(lo, c)| [*lo, lo + c.len()]),
    );
    cuts.sort_unstable();
    cuts.dedup();
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mut lanes = [0; B];
        let mut count = 0;
        // (An empty correction cannot hold the nonempty `a..b`.)
        for (l, (lo, c)) in corrections.iter().enumerate() {
            if *lo <= a && b <= lo + c.len() {
                lanes[count] = l;
                count += 1;
            }
        }
        // In blocks of rows that stay in L1 while each lane adds its share.
        for r0 in (a..b).step_by(CORRECTION_BLOCK) {
            let r1 = (r0 + CORRECTION_BLOCK).min(b);
            let rows = &mut delta[r0 + pad..r1 + pad];
            for &l in &lanes[..count] {
                let (lo, c) = &corrections[l];
                for (d, c) in rows.iter_mut().zip(&c[r0 - lo..r1 - lo]) {
                    d[l] += c;
                }
            }
        }
    }
}

/// Rows of the increment per block of [`add_corrections`] (64 rows of 8 lanes: 4 KB).
const CORRECTION_BLOCK: usize = 64;

/// Up to `B` runs advancing together.
pub(super) struct Batch<'r, J: Run, const B: usize> {
    sim: &'r Simulation<'r>,
    a0: f64,
    a1: f64,
    a2: f64,
    dt: f64,
    n: usize,
    pad: usize,
    reach: usize,
    rest: f64,
    two_dt: f64,
    /// Each lane's run and its state.
    slots: Vec<Option<(J, Lane)>>,
    q: Vec<[f64; B]>,
    s: Vec<[f64; B]>,
    pm: Vec<[f64; B]>,
    /// The rows whose increment may be nonzero in some lane after the last step.
    touched: Range<usize>,
    delta: Vec<[f64; B]>,
    observed: Vec<(f64, usize)>,
    energy: Option<Energy<B>>,
    sparse: Vec<(usize, [f64; B])>,
    sparse_flat: Vec<(usize, usize, usize, f64)>,
    /// Each lane's influence correction `Σ f·u*` of this step: its first row and its
    /// values (empty when it has none).
    corrections: Vec<(usize, Vec<f64>)>,
    /// [`add_corrections`]'s row cuts, kept between steps.
    cuts: Vec<usize>,
    elong: Vec<[f64; B]>,
    elong_lane: Vec<f64>,
    /// Each dropper's unstretched length in each lane.
    lengths: Vec<[f64; B]>,
    e_prev: Vec<[f64; B]>,
    e_rate: Vec<[f64; B]>,
    offset_lane: Vec<f64>,
}

impl<'r, J: Run, const B: usize> Batch<'r, J, B> {
    /// An empty batch on `sim`.
    pub fn new(sim: &'r Simulation<'r>) -> Self {
        let p = sim.params;
        let (a0, a1, a2) = p.newmark();
        let n = sim.structure.dofs();
        let nd = sim.droppers.len();
        // A dropper's force is k·e + β·k·ė, its share of the Rayleigh damping included. It
        // carries tension only: it is slack when that force would be compressive, and a
        // slack dropper's balancing force cancels all of it, so it carries nothing. With the
        // trapezoidal rule ė_{n+1} = (2/Δt)·(e_{n+1} − e_n) − ė_n, the force at the end of
        // the step is k'·e_{n+1} + g, k' = k + (2/Δt)·β·k, g = −β·k·((2/Δt)·e_n + ė_n):
        // e_n and ė_n of every dropper are carried for every lane.
        Self {
            sim,
            a0,
            a1,
            a2,
            dt: p.dt,
            n,
            // A step's solve reaches `reach` rows beyond its right-hand side (where
            // K_int⁻¹'s columns fall below the influence tolerance).
            pad: sim.dense.pad(),
            reach: sim.influence.half_width().max(sim.dense.pad()),
            rest: p.rest_tolerance,
            two_dt: 0.5 * a2,
            slots: (0..B).map(|_| None).collect(),
            q: vec![[0.0; B]; n],
            s: vec![[0.0; B]; n],
            pm: vec![[0.0; B]; n],
            touched: 0..0,
            // The increment, padded at both ends for the band kernels: row i at i + pad.
            delta: vec![[0.0; B]; sim.dense.padded_len()],
            observed: sim.structure.observed(),
            energy: p.record_energy.then(|| Energy::<B>::new(n)),
            sparse: Vec::new(),
            sparse_flat: Vec::new(),
            corrections: (0..B).map(|_| (0, Vec::new())).collect(),
            cuts: Vec::with_capacity(2 * B),
            elong: Vec::with_capacity(nd),
            elong_lane: Vec::with_capacity(nd),
            lengths: sim.droppers.iter().map(|d| [d.length; B]).collect(),
            e_prev: vec![[0.0; B]; nd],
            e_rate: vec![[0.0; B]; nd],
            offset_lane: Vec::with_capacity(nd),
        }
    }

    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether lane `l` holds no run.
    pub fn is_free(&self, l: usize) -> bool {
        self.slots[l].is_none()
    }

    /// Whether no lane holds a run.
    pub fn is_empty(&self) -> bool {
        self.slots.iter().all(Option::is_none)
    }

    /// Lane `l`'s run (which must be there).
    pub fn lane(&self, l: usize) -> &Lane {
        &self.slots[l].as_ref().expect("a run in the lane").1
    }

    /// Places `job` in the free lane `l`: its pantographs and its initial state, a run
    /// at rest in static equilibrium with its initial forces.
    pub fn place(&mut self, l: usize, job: J) -> Result<(), SolverError> {
        debug_assert!(self.slots[l].is_none());
        let mut lane = self.sim.lane(&job, self.a0, self.a1)?;
        let q0 = std::mem::take(&mut lane.q0);
        for (i, &v) in q0.iter().enumerate() {
            self.q[i][l] = v;
            self.s[i][l] = 0.0;
            self.pm[i][l] = 0.0;
        }
        for d in self.delta.iter_mut() {
            d[l] = 0.0;
        }
        // s' = K·q − f_const. A run starts at rest in the static equilibrium of its
        // initial forces f_0 (K·q_0 = f_const + f_0, solved by the setup), so s' is formed
        // from f_0 itself: that leaves out the solve's rounding residue, which would
        // otherwise keep the whole line from being at rest.
        for &(d, f) in &lane.f_prev {
            self.s[d][l] += DenseStep::scaled_stiffness_term(f);
        }
        for (k, m) in lane.members.iter().enumerate() {
            self.lengths[k][l] = m.length;
            self.e_prev[k][l] = q0[m.top] - q0[m.bottom] - m.length;
            self.e_rate[k][l] = 0.0;
        }
        if let Some(e) = self.energy.as_mut() {
            e.reset(l);
        }
        self.slots[l] = Some((job, lane));
        Ok(())
    }

    /// Empties lane `l`, returning its run and traces; its state is set to rest so that
    /// it stands still (a zero right-hand side and no forces give a zero increment).
    pub fn take(&mut self, l: usize) -> Option<(J, RunOutput)> {
        let (job, lane) = self.slots[l].take()?;
        // Its state is nonzero only on rows it touched, or, before its first step, on the
        // rows of its initial forces (`moving`).
        for i in cover(lane.touched.clone(), lane.moving.clone()) {
            self.s[i][l] = 0.0;
            self.pm[i][l] = 0.0;
        }
        let mut out = lane.out;
        out.stats.columns = self.sim.influence.len();
        Some((job, out))
    }

    /// [`Self::take`] when lane `l`'s run has taken all its steps.
    pub fn take_finished(&mut self, l: usize) -> Option<(J, RunOutput)> {
        match &self.slots[l] {
            Some((_, lane)) if lane.is_done() => self.take(l),
            _ => None,
        }
    }

    /// One time step of every lane whose run has steps left.
    pub fn step(&mut self) -> Result<(), SolverError> {
        let Self {
            sim,
            slots,
            q,
            s,
            pm,
            touched,
            delta,
            observed,
            energy,
            sparse,
            sparse_flat,
            corrections,
            cuts,
            elong,
            elong_lane,
            lengths,
            e_prev,
            e_rate,
            offset_lane,
            ..
        } = self;
        let sim = *sim;
        // Slices, not references to the vectors: one indirection less in the per-lane work.
        let (q, s, pm, delta) = (
            q.as_mut_slice(),
            s.as_mut_slice(),
            pm.as_mut_slice(),
            delta.as_mut_slice(),
        );
        let (elong, e_prev, e_rate) = (elong, e_prev.as_mut_slice(), e_rate.as_mut_slice());
        let observed = observed.as_slice();
        let (a0, a1, a2, dt, n) = (self.a0, self.a1, self.a2, self.dt, self.n);
        let (pad, reach, rest, two_dt) = (self.pad, self.reach, self.rest, self.two_dt);
        for (_, job, lane) in active(slots) {
            let t = lane.next_time(dt);
            lane.update_contacts(sim.structure, job, t)?;
        }
        // The known forces f_n enter the forward pass at their rows (trial right-hand
        // sides f_n + ŝ_n + p̂_n, formed row by row inside the forward pass).
        merge_sparse(
            sparse,
            sparse_flat,
            slots.iter().enumerate().flat_map(|(l, slot)| {
                slot.iter()
                    .filter(|(_, lane)| !lane.is_done())
                    .flat_map(move |(_, lane)| lane.f_prev.iter().map(move |&(d, f)| (d, l, f)))
            }),
        );
        // Each lane solves its moving rows and its known forces, plus the reach; the
        // passes cover them all.
        let mut solve = 0..0;
        for (_, _, lane) in active(slots) {
            let loaded = lane
                .f_prev
                .iter()
                .fold(lane.moving.clone(), |m, &(r, _)| cover(m, r..r + 1));
            lane.solve = if loaded.is_empty() {
                0..0
            } else {
                loaded.start.saturating_sub(reach)..(loaded.end + reach).min(n)
            };
            solve = cover(solve, lane.solve.clone());
        }
        // The rows the last step touched and this one does not solve are cleared.
        let keep_start = solve.start.clamp(touched.start, touched.end);
        let keep_end = solve.end.clamp(keep_start, touched.end);
        for r in (touched.start..keep_start).chain(keep_end..touched.end) {
            delta[r + pad] = [0.0; B];
        }
        sim.dense.forward(delta, s, pm, sparse, solve.clone());
        // Each lane as alone: zero after its own rows, so the backward pass starts there.
        let keep = Keep::<B>::new(|l| lane_of(slots, l).map(|lane| 0..lane.solve.end));
        keep.zero_outside(delta, solve.clone(), pad);
        sim.dense.backward(delta, solve.clone());
        let keep = Keep::<B>::new(|l| lane_of(slots, l).map(|lane| lane.solve.clone()));
        keep.zero_outside(delta, solve.clone(), pad);
        // Every dropper's known elongation e_n + δ_kn[top] − δ_kn[bottom], all lanes at
        // once (a row holds them all).
        elong.clear();
        elong.extend(sim.droppers.iter().zip(e_prev.iter()).map(|(d, e0)| {
            let (dt_, db) = (&delta[d.top + pad], &delta[d.bottom + pad]);
            std::array::from_fn::<f64, B, _>(|l| e0[l] + (dt_[l] - db[l]))
        }));
        let mut all_touched = solve.clone();
        for (_, c) in corrections.iter_mut() {
            c.clear();
        }
        for (l, job, lane) in active(slots) {
            let t = lane.next_time(dt);
            lane.touched = lane.solve.clone();
            // The contacts are taken out of the lane for the step (no copy) so that the
            // lane's other parts can change beside them.
            let cs = std::mem::take(&mut lane.contacts);
            for c in &cs {
                for &d in c.point.dofs() {
                    sim.influence.ensure(&sim.factor, d);
                }
            }
            for ((ps, st), pr) in lane
                .setups
                .iter()
                .zip(lane.pstate.iter_mut())
                .zip(job.pantographs())
            {
                let f_sta = ps.static_force_at(pr.model, t)?;
                st.predict(&f_sta, &ps.mass, &ps.damping, (a0, a1, a2));
            }
            // The known state as the active set needs it: without the response to the
            // slack-at-rest forces `phi`, which the dense state already holds (the
            // active set adds every dropper's whole force).
            let phi_cols = &lane.phi_cols;
            let qkn = |i: usize| q[i][l] + delta[i + pad][l] - sim.phi_response(phi_cols, i);
            elong_lane.clear();
            elong_lane.extend(elong.iter().zip(&lane.phi_elong).map(|(e, c)| e[l] - c));
            // Each dropper's g for this lane and step.
            offset_lane.clear();
            offset_lane.extend(
                sim.dropper_damping
                    .iter()
                    .enumerate()
                    .map(|(d, c)| -c * two_dt.mul_add(e_prev[d][l], e_rate[d][l])),
            );
            let known = Known {
                q: &qkn,
                elongation: elong_lane,
                offset: offset_lane,
                pantographs: &lane.pstate,
            };
            let iterations = sim.solve_small_system(
                lane.step,
                &cs,
                &known,
                &mut lane.system,
                &mut lane.out.slack_events,
            )?;
            lane.out.stats.iterations += iterations;
            lane.out.stats.max_iterations = lane.out.stats.max_iterations.max(iterations);
            let forces = &lane.system;
            // The forces found enter the right-hand side and the increment.
            std::mem::swap(&mut lane.f_old, &mut lane.f_prev);
            lane.f_prev.clear();
            for (ci, c) in cs.iter().enumerate() {
                let f = forces.contact[ci];
                if f != 0.0 {
                    for (dof, w) in c.point.terms() {
                        lane.f_prev.push((dof, f * w));
                    }
                }
            }
            // A dropper's force enters as its deviation from the force it had slack at
            // rest (`phi`): far from the pantograph that is zero, and its rows stay at
            // rest instead of keeping the whole line in the solve.
            let (phi, f_prev) = (&lane.phi, &mut lane.f_prev);
            let mut push_dropper = |di: usize, f: f64| {
                let dev = f - phi[di];
                if dev.abs() > PHI_ROUNDING * phi[di].abs().max(1.0) {
                    let d = &sim.droppers[di];
                    f_prev.push((d.top, dev));
                    f_prev.push((d.bottom, -dev));
                }
            };
            for &(di, f) in &forces.dropper {
                push_dropper(di, f);
            }
            for &di in &lane.phi_droppers {
                if forces.dropper.binary_search_by_key(&di, |e| e.0).is_err() {
                    push_dropper(di, 0.0);
                }
            }
            // Σ f·u* gathered over the union of the columns' windows (unit stride); it
            // is added to the increment with the other lanes' below.
            let (lo, hi) = sim.influence.span(lane.f_prev.iter().map(|&(d, _)| d));
            let (start, correction) = &mut corrections[l];
            if lo < hi {
                *start = lo;
                correction.resize(hi - lo, 0.0);
                for &(dof, f) in &lane.f_prev {
                    let col = sim.influence.column(dof);
                    let at = &mut correction[col.start - lo..col.start - lo + col.values.len()];
                    for (c, v) in at.iter_mut().zip(&col.values) {
                        *c = f.mul_add(*v, *c);
                    }
                }
                lane.touched = cover(lane.touched.clone(), lo..hi);
            }
            all_touched = cover(all_touched, lane.touched.clone());
            // Pantographs.
            let contact = &lane.system.contact;
            for (k, st) in lane.pstate.iter_mut().enumerate() {
                let own = cs.iter().zip(contact).filter(|(c, _)| c.panto == k);
                st.advance(own.map(|(c, &f)| (&c.knp, f)), a0, a2, dt);
            }
            lane.contacts = cs;
        }
        add_corrections(delta, pad, corrections, cuts);
        *touched = all_touched.clone();
        // One pass: M·δ by rows, K·δ = (K_int·δ − A·M·δ)/B with K_int·δ the full
        // right-hand side (its dense part formed again from the old s' and p), then
        // q += δ, s' += K·δ, p = (2/Δt)·M·δ − p (held scaled, see `step`); the sparse
        // forces' share of K·δ, (f_n + f_{n+1})/B, is added at their rows.
        sim.dense.update(delta, q, s, pm, all_touched.clone());
        // Rows a run alone would not have updated stay at rest.
        let keep = Keep::<B>::new(|l| lane_of(slots, l).map(|lane| lane.touched.clone()));
        keep.zero_outside(s, all_touched.clone(), 0);
        keep.zero_outside(pm, all_touched, 0);
        for (l, _, lane) in active(slots) {
            lane.out.stats.rows_updated += lane.touched.len();
            for &(d, f) in lane.f_prev.iter().chain(&lane.f_old) {
                s[d][l] += sim.dense.force_share(f);
            }
        }
        let touched_now: [Option<Range<usize>>; B] =
            std::array::from_fn(|l| lane_of(slots, l).map(|lane| lane.touched.clone()));
        let moving = at_rest_trimmed(s, pm, &touched_now, rest);
        for (slot, m) in slots.iter_mut().zip(moving) {
            if let (Some((_, lane)), Some(m)) = (slot.as_mut(), m) {
                lane.moving = m;
            }
        }
        for ((dr, len), (ep, er)) in sim
            .droppers
            .iter()
            .zip(lengths.iter())
            .zip(e_prev.iter_mut().zip(e_rate.iter_mut()))
        {
            let (top, bottom) = (&q[dr.top], &q[dr.bottom]);
            for l in 0..B {
                let e1 = top[l] - bottom[l] - len[l];
                er[l] = two_dt.mul_add(e1 - ep[l], -er[l]);
                ep[l] = e1;
            }
        }
        for (l, job, lane) in active(slots) {
            let t = lane.next_time(dt);
            if let Some(e) = energy.as_mut() {
                e.step(
                    l,
                    &delta[pad..pad + n],
                    q,
                    &sim.f_const,
                    sim.structure,
                    a1,
                    lane,
                );
            }
            lane.record(job, |i| q[i][l], sim.statics.rest(), observed, t)?;
            lane.step += 1;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Adds the corrections lane by lane, the direct way.
    fn add_each<const B: usize>(delta: &mut [[f64; B]], pad: usize, cs: &[(usize, Vec<f64>)]) {
        for (l, (lo, c)) in cs.iter().enumerate() {
            for (k, v) in c.iter().enumerate() {
                delta[lo + k + pad][l] += v;
            }
        }
    }

    #[test]
    fn corrections_are_added_as_lane_by_lane() {
        let (n, pad) = (700, 7);
        let mut seed = 11_u64;
        let mut next = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20 {
            let base: Vec<[f64; 8]> = (0..n + 2 * pad + 1)
                .map(|_| std::array::from_fn(|_| next() - 0.5))
                .collect();
            // Overlapping, nested, disjoint and empty spans, some longer than a block.
            let cs: Vec<(usize, Vec<f64>)> = (0..8)
                .map(|_| {
                    let lo = (next() * n as f64) as usize;
                    let len = if next() < 0.2 {
                        0
                    } else {
                        ((next() * (n - lo) as f64) as usize).max(1)
                    };
                    (lo, (0..len).map(|_| next() * 1e-3).collect())
                })
                .collect();
            let (mut a, mut b) = (base.clone(), base);
            add_corrections(&mut a, pad, &cs, &mut Vec::new());
            add_each(&mut b, pad, &cs);
            let bits =
                |d: &[[f64; 8]]| -> Vec<u64> { d.iter().flatten().map(|x| x.to_bits()).collect() };
            assert_eq!(bits(&a), bits(&b));
        }
    }
}
