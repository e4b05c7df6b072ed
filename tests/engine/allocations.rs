//! The joint set allocates nothing per step once it has run: a counting global allocator for
//! this test binary, counting per thread so that tests running beside each other do not mix.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nhfork::joints::f64::prelude::*;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is passed on to the system allocator unchanged; the counter is a plain
// thread-local cell that allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: as the caller's contract.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as the caller's contract.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: as the caller's contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(|c| c.get())
}

/// A chain of `n` point masses, each with its velocity across the line to the next (the last
/// to a fixed pivot): one group of n rows, coupled through their blades' geometry.
fn chain(n: usize) -> (RigidBodySet, NonholonomicJointSet) {
    let mut bodies = RigidBodySet::new();
    let colliders = ColliderSet::new();
    let pivot = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(n as f64, 0.0)));
    let masses: Vec<_> = (0..n)
        .map(|i| {
            let h = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(i as f64, 0.1 * i as f64))
                    .linvel(Vector::new(0.0, 1.0 + 0.1 * i as f64))
                    .additional_mass(1.0 + 0.05 * i as f64)
                    .can_sleep(false),
            );
            bodies[h].recompute_mass_properties_from_colliders(&colliders);
            h
        })
        .collect();
    let mut joints = NonholonomicJointSet::new();
    for (i, &m) in masses.iter().enumerate() {
        let next = masses.get(i + 1).copied().unwrap_or(pivot);
        joints.insert(KnifeEdge::new(m, Blade::AcrossLineTo(next)));
    }
    (bodies, joints)
}

/// Allocations made by the joint set over `steps` steps, not counting those inside the
/// rapier-step closure (here a bare drift, so there are none to subtract anyway).
fn steady_state_allocations(integrator: Integrator, n: usize, steps: usize) -> u64 {
    let (mut bodies, mut joints) = chain(n);
    let mut solver = NonholonomicSolver::with_integrator(integrator);
    let params = IntegrationParameters {
        dt: 1.0 / 240.0,
        ..Default::default()
    };
    let mut ij = ImpulseJointSet::new();
    let drift = |bodies: &mut RigidBodySet, _: &mut ImpulseJointSet, _: Vector| {
        for (_, b) in bodies.iter_mut() {
            if b.is_dynamic() {
                let p = b.translation() + b.linvel() * params.dt;
                b.set_translation(p, false);
            }
        }
    };
    let mut step = || {
        let (p, g) = (&params, Vector::ZERO);
        solver
            .step(&mut joints, &mut bodies, &mut ij, p, g, &(), drift)
            .unwrap();
    };
    // The first steps size the scratch buffers and build the groups.
    (0..3).for_each(|_| step());
    let before = allocations();
    (0..steps).for_each(|_| step());
    allocations() - before
}

#[test]
fn the_counter_counts() {
    let before = allocations();
    let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
    // A counter that missed allocations would make the zero below vacuous.
    assert!(allocations() > before);
    drop(v);
}

#[test]
fn no_allocation_per_step_for_groups_of_any_size() {
    for n in [1, 2, 7, 40] {
        for integrator in [Integrator::Geometric, Integrator::Projection] {
            let count = steady_state_allocations(integrator, n, 200);
            assert_eq!(count, 0, "{integrator:?}, a group of {n} rows");
        }
    }
}
