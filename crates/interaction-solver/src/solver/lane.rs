//! One run inside a batch: its pantographs, its small system, its rows of the catenary
//! that move, and its outputs (everything but the catenary vectors, which the batch holds
//! interleaved).

use std::ops::Range;

use nalgebra::DVector;

use super::pantograph::PantoState;
use super::system::{ContactNow, SmallSystem};
use super::{Run, Simulation};
use crate::error::SolverError;
use crate::output::{ContactTrace, ObservedTrace, RunOutput, SensorTrace};
use crate::setup::{setup_pantographs, LineGeometry};
use crate::statics::{checked_point, Statics};
use crate::structure::{Structure, TensionOnly, Varied};

/// The state of one run inside a batch.
pub(super) struct Lane {
    pub setups: Vec<crate::setup::PantoSetup>,
    pub pstate: Vec<PantoState>,
    /// The small system's state and buffers.
    pub system: SmallSystem,
    /// The contact points at the current step.
    pub contacts: Vec<ContactNow>,
    /// Each dropper's force when slack at the start (0 when taut); `f_prev` and `f_old`
    /// hold dropper forces less it.
    pub phi: Vec<f64>,
    /// The droppers with a nonzero `phi`, in order.
    pub phi_droppers: Vec<usize>,
    /// Their `(top, bottom, phi)`.
    pub phi_cols: Vec<(usize, usize, f64)>,
    /// Each dropper's elongation under the forces `phi` alone (`K_int⁻¹`'s response).
    pub phi_elong: Vec<f64>,
    pub f_prev: Vec<(usize, f64)>,
    /// The previous step's forces (their DoFs are cleared from the sparse buffer).
    pub f_old: Vec<(usize, f64)>,
    pub out: RunOutput,
    pub sensor_rows: Vec<(usize, usize, DVector<f64>)>,
    /// Steps of the run, and the steps done.
    pub steps: usize,
    pub step: usize,
    /// The initial state, moved into the batch when the lane is placed.
    pub q0: Vec<f64>,
    /// The run's own tension-only members (their lengths differ from the simulation's
    /// under a [`crate::StructureVariant`]).
    pub members: Vec<TensionOnly>,
    /// The run's own rest state and constant load, under a variant (else the
    /// simulation's).
    pub rest: Option<Vec<f64>>,
    pub f_const: Option<Vec<f64>>,
    /// Rows not at rest after the last step; the rows this step solves; the rows whose
    /// increment may be nonzero after this step. Each is what the run alone would have.
    pub moving: Range<usize>,
    pub solve: Range<usize>,
    pub touched: Range<usize>,
}

impl Lane {
    /// Whether the run has taken all its steps.
    pub fn is_done(&self) -> bool {
        self.step >= self.steps
    }

    /// Time at the end of the next step (s).
    pub fn next_time(&self, dt: f64) -> f64 {
        (self.step + 1) as f64 * dt
    }
}

impl Simulation<'_> {
    /// Places a run's pantographs and prepares its state and outputs.
    pub(super) fn lane(&self, job: &dyn Run, a0: f64, a1: f64) -> Result<Lane, SolverError> {
        crate::error::check_min("duration", job.duration(), 0.0, false)?;
        let p = self.params;
        // The traces are reserved for the whole run: bound it before anything is spent.
        let steps = super::check_run_steps(job.duration(), p.dt)?;
        let lateral = |x: f64| job.lateral(x);
        let wear = |x: f64| job.wear(x);
        let geometry = LineGeometry {
            lateral: &lateral,
            wear: &wear,
        };
        let varied = job
            .variant()
            .map(|v| Varied::new(self.structure, v))
            .transpose()?;
        let own_statics = varied.as_ref().map(|v| Statics::new(v)).transpose()?;
        let (structure, statics): (&dyn Structure, &Statics) = match (&varied, &own_statics) {
            (Some(v), Some(s)) => (v, s),
            _ => (self.structure, &self.statics),
        };
        let start = setup_pantographs(
            structure,
            statics,
            job.pantographs(),
            &geometry,
            p.contact_stiffness,
            job.duration(),
        )?;
        let members = match &varied {
            Some(v) => v.members().to_vec(),
            None => self.droppers.clone(),
        };
        let q0 = start.q;
        let slack: Vec<bool> = members.iter().map(|d| d.elongation(&q0) < 0.0).collect();
        // The initial forces are f_0 of the first step.
        // A dropper slack at the start carries its balancing force `phi`; the dense state
        // holds it as part of the equilibrium (ŝ and the sparse forces are kept relative to
        // it: the step's right-hand side is unchanged), so its f_0 deviation is zero.
        let phi: Vec<f64> = members
            .iter()
            .zip(&slack)
            .map(|(d, &s)| {
                if s {
                    d.stiffness * d.elongation(&q0)
                } else {
                    0.0
                }
            })
            .collect();
        let phi_droppers: Vec<usize> = (0..phi.len()).filter(|&d| slack[d]).collect();
        let phi_cols: Vec<(usize, usize, f64)> = phi_droppers
            .iter()
            .map(|&d| {
                let dr = &members[d];
                self.influence.ensure(&self.factor, dr.top);
                self.influence.ensure(&self.factor, dr.bottom);
                (dr.top, dr.bottom, phi[d])
            })
            .collect();
        let phi_elong: Vec<f64> = members
            .iter()
            .map(|d| self.phi_response(&phi_cols, d.top) - self.phi_response(&phi_cols, d.bottom))
            .collect();
        let mut f_prev = Vec::new();
        for ps in &start.pantographs {
            for (o, f) in ps.offsets.iter().zip(&ps.forces) {
                let wp = checked_point(self.structure, ps.start + o)?;
                for (d, w) in wp.terms() {
                    f_prev.push((d, f * w));
                }
            }
        }
        let pstate = start
            .pantographs
            .iter()
            .map(|ps| {
                let kint = &ps.mass * a0 + &ps.damping * a1 + &ps.stiffness;
                let kint_inv = kint
                    .try_inverse()
                    .ok_or(SolverError::Singular("pantograph K_int"))?;
                Ok(PantoState::new(ps.q0.clone(), kint_inv))
            })
            .collect::<Result<_, SolverError>>()?;
        let mut out = RunOutput {
            dt: p.dt,
            ..RunOutput::default()
        };
        let mut sensor_rows = Vec::new();
        for (k, pr) in job.pantographs().iter().enumerate() {
            for c in pr.model.contacts() {
                out.contacts.push(ContactTrace {
                    pantograph: k,
                    name: c.name.clone(),
                    x: Vec::with_capacity(steps),
                    y: Vec::with_capacity(steps),
                    force: Vec::with_capacity(steps),
                    height: Vec::with_capacity(steps),
                    uplift: Vec::with_capacity(steps),
                });
            }
            for (i, sn) in pr.model.sensors().iter().enumerate() {
                out.sensors.push(SensorTrace {
                    pantograph: k,
                    name: sn.name.clone(),
                    y: sn.y,
                    x: Vec::with_capacity(steps),
                    acceleration: Vec::with_capacity(steps),
                });
                sensor_rows.push((k, i, pr.model.sensor_shape(i)?));
            }
        }
        out.observed = self
            .structure
            .observed()
            .iter()
            .map(|&(x, _)| ObservedTrace {
                x,
                uplift: Vec::with_capacity(steps),
            })
            .collect();
        let moving = f_prev
            .iter()
            .fold(0..0, |r, &(d, _)| super::rows::cover(r, d..d + 1));
        let energy = p.record_energy;
        Ok(Lane {
            setups: start.pantographs,
            pstate,
            system: SmallSystem::new(slack),
            contacts: Vec::new(),
            phi,
            phi_droppers,
            phi_cols,
            phi_elong,
            f_prev,
            f_old: Vec::new(),
            out,
            sensor_rows,
            steps,
            step: 0,
            q0,
            members,
            rest: own_statics.as_ref().map(|s| s.rest().to_vec()),
            f_const: varied.filter(|_| energy).map(|v| v.constant_load()),
            moving,
            solve: 0..0,
            touched: 0..0,
        })
    }
}

impl Lane {
    /// Places the contact points at time `t`, in the buffers of the last step.
    pub fn update_contacts(
        &mut self,
        structure: &dyn Structure,
        job: &dyn Run,
        t: f64,
    ) -> Result<(), SolverError> {
        let mut i = 0;
        for (k, (pr, ps)) in job.pantographs().iter().zip(&self.setups).enumerate() {
            for (ci, &o) in ps.offsets.iter().enumerate() {
                let x = ps.position(o, t);
                let y = job.lateral(x);
                let point = checked_point(structure, x)?;
                if i == self.contacts.len() {
                    self.contacts.push(ContactNow {
                        x,
                        y,
                        panto: k,
                        point,
                        np: DVector::zeros(0),
                        knp: DVector::zeros(ps.q0.len()),
                        base: ps.base,
                        wear: 0.0,
                    });
                }
                let c = &mut self.contacts[i];
                (c.x, c.y, c.panto, c.point) = (x, y, k, point);
                c.base = ps.base;
                c.wear = job.wear(x);
                pr.model.contact_shape_into(ci, y, &mut c.np)?;
                c.knp.gemv(1.0, &self.pstate[k].kint_inv, &c.np, 0.0);
                i += 1;
            }
        }
        Ok(())
    }

    /// Appends this step's samples; `q_static` is the simulation's rest state, used
    /// unless the run has its own.
    pub fn record(
        &mut self,
        job: &dyn Run,
        q: impl Fn(usize) -> f64,
        q_static: &[f64],
        observed: &[(f64, usize)],
        t: f64,
    ) -> Result<(), SolverError> {
        let q_static = self.rest.as_deref().unwrap_or(q_static);
        for (ci, c) in self.contacts.iter().enumerate() {
            let tr = &mut self.out.contacts[ci];
            let h: f64 = c.point.terms().map(|(d, w)| w * q(d)).sum();
            let h0 = c.point.value(q_static);
            tr.x.push(c.x);
            tr.y.push(c.y);
            tr.force.push(self.system.contact[ci]);
            tr.height.push(h);
            tr.uplift.push(h - h0);
        }
        for (si, (k, i, row)) in self.sensor_rows.iter().enumerate() {
            let sensor = &job.pantographs()[*k].model.sensors()[*i];
            let ps = &self.setups[*k];
            self.out.sensors[si]
                .x
                .push(ps.position(ps.offsets[sensor.contact], t));
            self.out.sensors[si]
                .acceleration
                .push(row.dot(&self.pstate[*k].a));
        }
        for (tr, &(_, dof)) in self.out.observed.iter_mut().zip(observed) {
            tr.uplift.push(q(dof) - q_static[dof]);
        }
        self.out.stats.steps += 1;
        Ok(())
    }
}
