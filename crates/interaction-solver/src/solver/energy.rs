//! The energy bookkeeping of [`crate::EnergyTrace`], lane by lane; products are formed
//! afresh from the structure's matrices, independently of the carried `K·q` and `M·q̇`.

use super::lane::Lane;
use crate::output::EnergyTrace;
use crate::structure::Structure;

pub(super) struct Energy<const B: usize> {
    vel: Vec<[f64; B]>,
    change: [f64; B],
    work: [f64; B],
    dissipated: [f64; B],
}

fn lane_of<const B: usize>(v: &[[f64; B]], l: usize) -> Vec<f64> {
    v.iter().map(|x| x[l]).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl<const B: usize> Energy<B> {
    /// Runs start at rest.
    pub fn new(n: usize) -> Self {
        Energy {
            vel: vec![[0.0; B]; n],
            change: [0.0; B],
            work: [0.0; B],
            dissipated: [0.0; B],
        }
    }

    /// Lane `l` starts a run, at rest.
    pub fn reset(&mut self, l: usize) {
        for v in &mut self.vel {
            v[l] = 0.0;
        }
        (self.change[l], self.work[l], self.dissipated[l]) = (0.0, 0.0, 0.0);
    }

    /// Books lane `l`'s step: `delta` = q_{n+1} − q_n, `q` = q_{n+1}; the lane's sparse
    /// forces f_n (`f_old`) and f_{n+1} (`f_prev`), its constant load (its own under a
    /// variant, else the structure's `f_const`).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        l: usize,
        delta: &[[f64; B]],
        q: &[[f64; B]],
        f_const: &[f64],
        st: &dyn Structure,
        two_over_dt: f64,
        lane: &mut Lane,
    ) {
        let (alpha, beta) = st.rayleigh();
        let d = lane_of(delta, l);
        let v0 = lane_of(&self.vel, l);
        let v1: Vec<f64> = d
            .iter()
            .zip(&v0)
            .map(|(di, vi)| two_over_dt * di - vi)
            .collect();
        for (i, vi) in v1.iter().enumerate() {
            self.vel[i][l] = *vi;
        }
        let (md, kd) = (st.mass().mul_vec(&d), st.stiffness().mul_vec(&d));
        let dv: Vec<f64> = v1.iter().zip(&v0).map(|(a, b)| a - b).collect();
        let sv: Vec<f64> = v1.iter().zip(&v0).map(|(a, b)| a + b).collect();
        let mdv = st.mass().mul_vec(&dv);
        // ½(q_n + q_{n+1}) = q_{n+1} − ½δ.
        let qm: Vec<f64> = lane_of(q, l)
            .iter()
            .zip(&d)
            .map(|(a, b)| a - 0.5 * b)
            .collect();
        let f_const = lane.f_const.as_deref().unwrap_or(f_const);
        self.change[l] += 0.5 * dot(&sv, &mdv) + dot(&qm, &kd) - dot(f_const, &d);
        // The sparse forces are held less the droppers' constant `phi`, whose work over
        // the step is φ·δ.
        let phi_work: f64 = lane
            .phi_droppers
            .iter()
            .map(|&k| {
                let dr = &lane.members[k];
                lane.phi[k] * (d[dr.top] - d[dr.bottom])
            })
            .sum();
        let f_sum: f64 = lane
            .f_prev
            .iter()
            .chain(&lane.f_old)
            .map(|&(i, f)| d[i] * f)
            .sum::<f64>()
            + 2.0 * phi_work;
        self.work[l] += 0.5 * f_sum;
        // ½ δᵀC(q̇_n + q̇_{n+1}) with q̇_n + q̇_{n+1} = (2/Δt)·δ.
        self.dissipated[l] += 0.5 * two_over_dt * (alpha * dot(&d, &md) + beta * dot(&d, &kd));
        let trace = lane.out.energy.get_or_insert_with(EnergyTrace::default);
        trace.change.push(self.change[l]);
        trace.work.push(self.work[l]);
        trace.dissipated.push(self.dissipated[l]);
    }
}
