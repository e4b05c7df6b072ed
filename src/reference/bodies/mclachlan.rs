//! McLachlan & Perlmutter's discrete Lagrange–d'Alembert step (2006, their (4.18)) for planar
//! bodies ([`crate::bodies`]), at a fixed step, in the dynamic bodies' (x, y, θ): the knife
//! edges as velocity rows, the revolutes as positions Φ(q) = 0 at each step's end, and every
//! row at velocity level after (nonholonomic RATTLE). An implementation of its own, checked
//! against [`super::BodiesReference`]; the plugin solves rapier's joints by the same scheme.
//!
//! Not the generic [`crate::reference::mclachlan::mclachlan_step`]: that one is sized at
//! compile time (the fork's and the sleigh's N and K), has no position rows and no end
//! projection, and the fork's and sleigh's figures rest on it bit for bit; a scene's sizes are
//! known only at run time.

mod failure;
mod step;

pub use failure::{BodiesStepFailure, MAX_NEWTON_ITERATIONS};
pub use step::{BodiesStep, bodies_step};

use nalgebra::DVector;

use crate::bodies::{BodiesScene, BodiesState, constraint_rows, contacts};

/// A scene stepped by (4.18) at a fixed step. Give it velocities on J v = 0
/// ([`crate::bodies::project_velocities`]) and revolutes closed: the step keeps both, it does
/// not settle them.
pub struct BodiesMcLachlan {
    scene: BodiesScene,
    q: DVector<f64>,
    v: DVector<f64>,
    /// The velocity the next step drifts with ([`BodiesStep::v_drift`]).
    v_drift: DVector<f64>,
    lambda: DVector<f64>,
    dt: f64,
    steps: u64,
    most_iterations: usize,
}

impl BodiesMcLachlan {
    /// From `start` at t = 0, stepping by `dt`; refuses a step that is not positive and finite,
    /// a scene whose disks could meet a wall or each other (there is no impact law here) and
    /// one whose blades may skid (no active set here).
    pub fn new(
        scene: BodiesScene,
        start: &BodiesState,
        dt: f64,
    ) -> Result<Self, BodiesStepFailure> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(BodiesStepFailure::Step { dt });
        }
        let count = contacts(&scene).len();
        if count > 0 {
            return Err(BodiesStepFailure::Contacts { count });
        }
        let limited = (scene.knife_edges().iter())
            .filter(|e| e.max_lateral_force.is_some())
            .count();
        if limited > 0 {
            return Err(BodiesStepFailure::LateralLimits { count: limited });
        }
        let y = start.to_vector(&scene);
        let n = scene.dof_count();
        Ok(Self {
            lambda: DVector::zeros(constraint_rows(&scene).len()),
            q: y.rows(0, n).into_owned(),
            v: y.rows(n, n).into_owned(),
            v_drift: y.rows(n, n).into_owned(),
            scene,
            dt,
            steps: 0,
            most_iterations: 0,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &BodiesScene {
        &self.scene
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The time reached: steps × dt.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// The state reached.
    pub fn state(&self) -> BodiesState {
        step::state_of(&self.scene, &self.q, &self.v)
    }

    /// λ of the last step, in row order ([`constraint_rows`]); zeros before any step.
    pub fn multipliers(&self) -> &DVector<f64> {
        &self.lambda
    }

    /// The most Newton iterations any step has taken so far.
    pub fn most_newton_iterations(&self) -> usize {
        self.most_iterations
    }

    /// One step; on a failure the state stays the one before it.
    pub fn step(&mut self) -> Result<(), BodiesStepFailure> {
        let next = bodies_step(&self.scene, &self.q, &self.v_drift, &self.lambda, self.dt)?;
        self.q = next.q;
        self.v = next.v;
        self.v_drift = next.v_drift;
        self.lambda = next.lambda;
        self.most_iterations = self.most_iterations.max(next.iterations);
        self.steps += 1;
        Ok(())
    }

    /// Steps until the step nearest `t` (never back) and gives the state there.
    pub fn advance_to(&mut self, t: f64) -> Result<BodiesState, BodiesStepFailure> {
        let target = (t / self.dt).round() as u64;
        while self.steps < target {
            self.step()?;
        }
        Ok(self.state())
    }
}
