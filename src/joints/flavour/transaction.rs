//! A step as a transaction: every body's state (and every joint's warm start) saved before the
//! step, each input checked finite, and all of it put back if the step fails, so that a failed
//! step leaves the world as it found it. Rapier's own quarantine (a body it disables when its
//! state went non-finite inside its step) is a failure too.

use super::NonholonomicError;
use super::joint::JointImpulse;
use super::rapier::data::Index;
use super::rapier::math::{Pose, Real, Vector};
use super::rapier::prelude::{
    RigidBody, RigidBodyAdditionalMassProps, RigidBodyHandle, RigidBodySet, RigidBodyType,
};
use super::set::NonholonomicJointSet;

/// What a step may change of one body, as it was before the step.
#[derive(Clone, Copy, Debug)]
pub(super) struct BodyRecord {
    handle: RigidBodyHandle,
    position: Pose,
    /// A kinematic body's target (its position for the others).
    next_position: Pose,
    linvel: Vector,
    angvel: Real,
    force: Vector,
    torque: Real,
    gravity_scale: Real,
    enabled: bool,
    sleeping: bool,
}

/// The bodies and joints as they were before the step under way (buffers kept from step to
/// step: a step allocates nothing once they have grown).
#[derive(Clone, Debug, Default)]
pub(super) struct Transaction {
    bodies: Vec<BodyRecord>,
    joints: Vec<(Index, JointImpulse, f64)>,
}

impl Transaction {
    /// Saves every body of `bodies` and every joint's impulse and multiplier; a body whose pose,
    /// velocity, user force, gravity scale or mass is NaN or infinite is refused, before
    /// rapier's step would hide it (rapier disables such a body and zeroes it).
    pub fn begin(
        &mut self,
        bodies: &RigidBodySet,
        joints: &NonholonomicJointSet,
    ) -> Result<(), NonholonomicError> {
        self.bodies.clear();
        self.bodies.reserve(bodies.len());
        for (handle, rb) in bodies.iter() {
            let record = BodyRecord::of(handle, rb);
            if record.enabled && !record.finite_with(rb) {
                return Err(NonholonomicError::NonFinite { body: handle });
            }
            self.bodies.push(record);
        }
        self.joints.clear();
        let saved = (joints.joints.iter()).map(|(i, j)| (i, j.impulse, j.multiplier));
        self.joints.extend(saved);
        Ok(())
    }

    /// The first body that rapier's step disabled: rapier's quarantine of a state that went
    /// non-finite inside its step (it rolled the body back, zeroed it and disabled it).
    pub fn quarantined(&self, bodies: &RigidBodySet) -> Result<(), NonholonomicError> {
        let disabled =
            |r: &&BodyRecord| r.enabled && bodies.get(r.handle).is_some_and(|b| !b.is_enabled());
        match self.bodies.iter().find(disabled) {
            Some(r) => Err(NonholonomicError::Quarantined { body: r.handle }),
            None => Ok(()),
        }
    }

    /// Puts every saved body and joint back as it was before the step.
    pub fn roll_back(&self, bodies: &mut RigidBodySet, joints: &mut NonholonomicJointSet) {
        for r in &self.bodies {
            if let Some(rb) = bodies.get_mut(r.handle) {
                r.restore(rb);
            }
        }
        for &(i, impulse, multiplier) in &self.joints {
            if let Some(j) = joints.joints.get_mut(i) {
                j.impulse = impulse;
                j.multiplier = multiplier;
            }
        }
    }
}

impl BodyRecord {
    fn of(handle: RigidBodyHandle, rb: &RigidBody) -> Self {
        Self {
            handle,
            position: *rb.position(),
            next_position: *rb.next_position(),
            linvel: rb.linvel(),
            angvel: rb.angvel(),
            force: rb.user_force(),
            torque: rb.user_torque(),
            gravity_scale: rb.gravity_scale(),
            enabled: rb.is_enabled(),
            sleeping: rb.is_sleeping(),
        }
    }

    /// Whether everything rapier's step reads of the body is finite: what the record saved
    /// (the pose and target, the velocity, the user force and torque, the gravity scale), and
    /// the body's mass as computed and as given (an additional mass takes effect only inside
    /// rapier's step).
    fn finite_with(&self, rb: &RigidBody) -> bool {
        let (p, q) = (&self.position, &self.next_position);
        let mp = rb.mass_properties();
        let local = &mp.local_mprops;
        finite_given_mass(rb)
            && all_finite([
                p.translation.x,
                p.translation.y,
                p.rotation.re,
                p.rotation.im,
                q.translation.x,
                q.translation.y,
                q.rotation.re,
                q.rotation.im,
                self.linvel.x,
                self.linvel.y,
                self.angvel,
                self.force.x,
                self.force.y,
                self.torque,
                self.gravity_scale,
                mp.effective_inv_mass.x,
                mp.effective_inv_mass.y,
                mp.effective_world_inv_inertia,
                local.local_com.x,
                local.local_com.y,
                local.inv_mass,
                local.inv_principal_inertia,
            ])
    }

    /// Writes the record back through rapier's setters (which mark the body changed, so that
    /// rapier moves its colliders with it in the next step).
    fn restore(&self, rb: &mut RigidBody) {
        rb.set_enabled(self.enabled);
        rb.set_position(self.position, false);
        if self.next_position != self.position {
            rb.set_next_kinematic_position(self.next_position);
        }
        if self.sleeping && !rb.is_sleeping() {
            rb.sleep();
        } else if !self.sleeping && rb.is_sleeping() {
            rb.wake_up(true);
        }
        set_velocity(rb, self.linvel, self.angvel);
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force(self.force, false);
        rb.add_torque(self.torque, false);
        rb.set_gravity_scale(self.gravity_scale, false);
    }
}

/// Rapier's velocity setters ignore a position-based kinematic body (its step derives the
/// velocity from the target): a changed one is set as a velocity-based body's, its type then
/// put back.
fn set_velocity(rb: &mut RigidBody, linvel: Vector, angvel: Real) {
    let kind = rb.body_type();
    let derived = kind == RigidBodyType::KinematicPositionBased
        && (rb.linvel() != linvel || rb.angvel() != angvel);
    if derived {
        rb.set_body_type(RigidBodyType::KinematicVelocityBased, false);
    }
    rb.set_linvel(linvel, false);
    rb.set_angvel(angvel, false);
    if derived {
        rb.set_body_type(kind, false);
    }
}

/// Whether the body's additional mass, if it has one, is finite.
fn finite_given_mass(rb: &RigidBody) -> bool {
    match rb.mass_properties().additional_local_mprops.as_deref() {
        None => true,
        Some(RigidBodyAdditionalMassProps::Mass(m)) => m.is_finite(),
        Some(RigidBodyAdditionalMassProps::MassProps(p)) => {
            p.local_com.is_finite() && p.inv_mass.is_finite() && p.inv_principal_inertia.is_finite()
        }
    }
}

/// Whether every value is finite, in one test: x − x is 0 for a finite x and NaN for a NaN
/// or an infinity, and NaN survives the sums. Four sums, not one chain of them, so that the
/// adds need not wait on each other. (With a test and a branch per value, the save cost the
/// yard's 1,201 bodies 191 instructions a body; so, 123.)
// x − x is the test, not a slip.
#[allow(clippy::eq_op)]
fn all_finite<const N: usize>(values: [Real; N]) -> bool {
    let mut sums: [Real; 4] = [0.0; 4];
    for (i, x) in values.iter().enumerate() {
        sums[i % 4] += x - x;
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) == 0.0
}
