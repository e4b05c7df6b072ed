//! Drive: a force and a torque along a body's own axes (a car's engine and brakes, a robot's
//! wheels), set per frame and evaluated by the geometric step where it needs the forces, so
//! that they turn with the body inside the step.

use super::Real;
use super::forces::{BodyPoses, ForceField};
use super::rapier::math::Vector;
use super::rapier::prelude::RigidBodyHandle;

/// A force along a body's own axes, applied at a point of the body, and a torque.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Drive {
    /// The force, in the body's frame (x forward for a car whose blades lie along x).
    pub force: Vector,
    /// Where it acts, in the body's frame (from the body's origin, as rapier's anchors are).
    pub point: Vector,
    /// A torque besides the force's own about the centre of mass.
    pub torque: Real,
}

impl Drive {
    /// No force and no torque.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The force, in the body's frame.
    #[must_use]
    pub fn force(mut self, force: Vector) -> Self {
        self.force = force;
        self
    }

    /// Where the force acts, in the body's frame.
    #[must_use]
    pub fn point(mut self, point: Vector) -> Self {
        self.point = point;
        self
    }

    /// The torque.
    #[must_use]
    pub fn torque(mut self, torque: Real) -> Self {
        self.torque = torque;
        self
    }
}

/// The drives of the bodies, a [`ForceField`]: give it to the solver's step (with another
/// field as a pair, `&(drives, field)`) and set each body's [`Drive`] every frame. Like any
/// field it acts on the bodies of the joints' groups; a body with no joint takes its force
/// through rapier (`add_force`), at first order in its turn.
///
/// ```
/// use nhfork::joints::f64::prelude::*;
///
/// // A skate from rest, pushed forward along its blade at 1 N with mass 1: v = t.
/// let mut world = PhysicsWorld { gravity: Vector::ZERO, ..Default::default() };
/// let skate = world.bodies.insert(
///     RigidBodyBuilder::dynamic()
///         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.1)),
/// );
/// world.bodies[skate].recompute_mass_properties_from_colliders(&world.colliders);
/// let mut joints = NonholonomicJointSet::new();
/// joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
/// let mut drives = Drives::new();
/// let mut solver = NonholonomicSolver::new();
/// for _ in 0..60 {
///     drives.set(skate, Drive::new().force(Vector::new(1.0, 0.0)));
///     solver.step_world(&mut joints, &mut world, &drives)?;
/// }
/// assert!((world.bodies[skate].linvel().x - 1.0).abs() < 1e-12);
/// # Ok::<(), NonholonomicError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Drives {
    /// Sorted by body, each body once.
    drives: Vec<(RigidBodyHandle, Drive)>,
}

impl Drives {
    /// No drives.
    pub fn new() -> Self {
        Self::default()
    }

    fn find(&self, body: RigidBodyHandle) -> Result<usize, usize> {
        let key = body.into_raw_parts();
        self.drives
            .binary_search_by_key(&key, |(h, _)| h.into_raw_parts())
    }

    /// Sets `body`'s drive (replacing the one it had).
    pub fn set(&mut self, body: RigidBodyHandle, drive: Drive) {
        match self.find(body) {
            Ok(i) => self.drives[i].1 = drive,
            Err(i) => self.drives.insert(i, (body, drive)),
        }
    }

    /// Removes `body`'s drive, returning it.
    pub fn remove(&mut self, body: RigidBodyHandle) -> Option<Drive> {
        self.find(body).ok().map(|i| self.drives.remove(i).1)
    }

    /// `body`'s drive, if it has one.
    pub fn get(&self, body: RigidBodyHandle) -> Option<&Drive> {
        self.find(body).ok().map(|i| &self.drives[i].1)
    }
}

impl ForceField for Drives {
    /// The drive turned into the world with the body as it is at this stage of the step: the
    /// force R f, and the torque τ plus (R p − c) × R f about the centre of mass c.
    fn force(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector, Real) {
        let (Some(drive), Some(frame), Some(com)) =
            (self.get(body), at.frame(body), at.center_of_mass(body))
        else {
            return (Vector::ZERO, 0.0);
        };
        let force = frame.rotation * drive.force;
        let lever = frame * drive.point - com;
        (force, drive.torque + lever.perp_dot(force))
    }
}

/// Two fields together: their forces and torques add.
impl<A: ForceField, B: ForceField> ForceField for (A, B) {
    fn force(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector, Real) {
        let ((f, t), (g, u)) = (self.0.force(body, at), self.1.force(body, at));
        (f + g, t + u)
    }
}
