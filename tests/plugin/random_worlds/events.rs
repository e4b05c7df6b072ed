//! The mid-run events of a random world: removals, and a NaN or an infinity written into a
//! body through rapier's own setters, as a user's bug would write it.

use nhfork::joints::f64::prelude::*;

use super::spec::{Built, Event, Target};

/// What an event did: the body it made non-finite, if the value took (rapier's setters drop a
/// velocity given to a fixed body, and a force given to any body but a dynamic one).
pub fn apply(built: &mut Built, event: Event) -> Option<RigidBodyHandle> {
    let w = &mut built.world;
    match event {
        Event::RemoveBody(i) => {
            let h = *i.get(&built.bodies);
            w.bodies.remove(
                h,
                &mut w.islands,
                &mut w.colliders,
                &mut w.impulse_joints,
                &mut w.multibody_joints,
                &mut w.soft_bodies,
                true,
            );
        }
        Event::RemoveKnife(i) if !built.knives.is_empty() => {
            built.joints.remove(*i.get(&built.knives));
        }
        Event::RemoveJoint(i) if !built.rapier_joints.is_empty() => {
            w.impulse_joints.remove(*i.get(&built.rapier_joints), true);
        }
        Event::RemoveCollider(i) if !built.colliders.is_empty() => {
            let h = *i.get(&built.colliders);
            w.colliders
                .remove(h, &mut w.islands, &mut w.bodies, &mut w.soft_bodies, true);
        }
        Event::Inject(i, Target::Field, which) => {
            let h = *i.get(&built.bodies);
            let x = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][which as usize];
            *built.field_nan.lock().unwrap() = Some((h, x));
            return field_sees(built, h).then_some(h);
        }
        Event::Inject(i, target, which) => {
            let h = *i.get(&built.bodies);
            let rb = w.bodies.get_mut(h)?;
            inject(
                rb,
                target,
                [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][which as usize],
            );
            return (!finite(rb)).then_some(h);
        }
        _ => {}
    }
    None
}

/// Whether the next step evaluates the field on `body`: an awake dynamic body with a knife
/// edge whose bodies are all there (the field sees the bodies of the joints' groups).
fn field_sees(built: &Built, body: RigidBodyHandle) -> bool {
    let bodies = &built.world.bodies;
    let awake = bodies
        .get(body)
        .is_some_and(|b| b.is_dynamic() && b.is_enabled() && !b.is_sleeping());
    let grouped = built.joints.iter().any(|(_, j)| {
        let ends = j.kind.bodies();
        j.enabled && ends[0] == Some(body) && ends.iter().flatten().all(|b| bodies.contains(*b))
    });
    awake && grouped
}

fn inject(rb: &mut RigidBody, target: Target, x: f64) {
    match target {
        Target::LinVel => rb.set_linvel(Vector::new(x, 0.0), true),
        Target::AngVel => rb.set_angvel(x, true),
        Target::Force => rb.add_force(Vector::new(0.0, x), true),
        Target::Torque => rb.add_torque(x, true),
        Target::Mass => rb.set_additional_mass(x, true),
        Target::Field => unreachable!("the field's value is the test's, not the body's"),
    }
}

/// The test's own reading of what it may have made non-finite.
fn finite(rb: &RigidBody) -> bool {
    let mass = match rb.mass_properties().additional_local_mprops.as_deref() {
        Some(RigidBodyAdditionalMassProps::Mass(m)) => m.is_finite(),
        _ => true,
    };
    rb.linvel().is_finite()
        && rb.angvel().is_finite()
        && rb.user_force().is_finite()
        && rb.user_torque().is_finite()
        && mass
}
